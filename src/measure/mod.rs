//! The measuring tools, above the pipeline they measure: throughput and per-pass costs
//! (`bench`), the outputs' costs (`output_bench`), golden images (`golden`), accuracy studies
//! (`study`) and validation against experiments and analytic states (`validation`).

pub mod bench;
pub mod golden;
pub mod output_bench;
pub mod study;
pub mod validation;
