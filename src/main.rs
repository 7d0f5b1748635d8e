//! The `flexrom` command line: parse arguments, run, map errors to exit codes.
//! Exit status: 0 on success, 1 on a user error (bad input, nonconvergence); a panic (101) is a bug.

fn main() {
    if let Err(err) = flexrom::cli::run() {
        eprintln!("error: {err:#}");
        std::process::exit(1);
    }
}
