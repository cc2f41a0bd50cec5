fn main() -> std::process::ExitCode {
    wgsph::cli::main()
}
