//! `vs6d-sim scenarios`: the scenario files of a directory, one path a line (for shell
//! loops and `make`), or with their descriptions (`--describe`).

use std::path::PathBuf;

use clap::Args;
use vs6d_sim::kinematic::load_kinematic;
use vs6d_sim::scenario::{kinematic_files, load, scenario_files, SCENARIO_DIR};

/// Arguments of `vs6d-sim scenarios`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  vs6d-sim scenarios\n  \
for s in $(vs6d-sim scenarios); do vs6d-sim run \"$s\"; done\n  vs6d-sim scenarios --describe")]
pub struct ScenariosArgs {
    /// Directory to list.
    #[arg(default_value = SCENARIO_DIR)]
    pub dir: PathBuf,
    /// Load each file and print its description after a tab (a file that does not load
    /// fails the command with its error).
    #[arg(long)]
    pub describe: bool,
}

/// Run the subcommand.
/// The arm scenarios first, then the kinematic ones (`[plant] kind = "kinematic"`).
pub fn run(args: &ScenariosArgs) -> anyhow::Result<()> {
    for file in scenario_files(&args.dir)? {
        if args.describe {
            let scenario = load(&file)?;
            println!("{}\t{}", file.display(), scenario.spec.description);
        } else {
            println!("{}", file.display());
        }
    }
    for file in kinematic_files(&args.dir)? {
        if args.describe {
            let text = std::fs::read_to_string(&file)?;
            println!("{}\t{}", file.display(), load_kinematic(&file, &text)?.description);
        } else {
            println!("{}", file.display());
        }
    }
    Ok(())
}
