use clap::Parser;

fn main() {
    let cli = vbisweep::cli::Cli::parse();
    match vbisweep::cli::run(cli) {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
