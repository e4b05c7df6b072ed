fn main() -> std::process::ExitCode {
    nhfork::cli::main()
}
