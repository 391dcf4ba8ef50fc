//! The three commands without the rest of `colony` (for trying the crate on its own):
//! `cargo run --release -p colony-figures --example figures_cli -- figures RUN_DIR`.
fn main() -> std::process::ExitCode {
    let cmd = clap::Command::new("figures_cli")
        .subcommand_required(true)
        .subcommand(colony_figures::figures_command())
        .subcommand(colony_figures::report_command())
        .subcommand(colony_figures::movie_command());
    let m = cmd.get_matches();
    let code = match m.subcommand() {
        Some(("figures", m)) => colony_figures::run_figures(m),
        Some(("report", m)) => colony_figures::run_report(m),
        Some(("movie", m)) => colony_figures::run_movie(m),
        _ => 2,
    };
    std::process::ExitCode::from(code)
}
