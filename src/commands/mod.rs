//! One module per subcommand: each takes its parsed arguments, calls the library and prints.

pub mod bench;
pub mod check;
pub mod info;
pub mod inspect;
pub mod run;
pub mod slurm;
pub mod study;
pub mod validate;
