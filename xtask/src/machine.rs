//! Where and when a benchmark ran: machine, load, date, commit, target directory.

use crate::Result;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The conditions of a benchmark run, for the report.
#[derive(Clone, Debug, Serialize)]
pub struct Machine {
    /// CPU model (`model name` of /proc/cpuinfo).
    pub cpu_model: String,
    /// CPUs this process may use (what `nproc` prints).
    pub nproc: usize,
    /// 1, 5 and 15 minute load averages when the run started: other work on the machine
    /// lowers the figures.
    pub load_average: String,
    /// Start of the run, UTC, ISO 8601.
    pub date_utc: String,
    /// `git rev-parse --short HEAD`, with `+dirty` when tracked files have changes.
    pub commit: String,
}

impl Machine {
    /// Reads the machine's description now.
    pub fn describe(workspace: &Path) -> Self {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let cpu_model = cpuinfo
            .lines()
            .find_map(|l| l.strip_prefix("model name")?.split_once(':').map(|(_, m)| m.trim().to_string()))
            .unwrap_or_else(|| "unknown".into());
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        let load_average = load.split_whitespace().take(3).collect::<Vec<_>>().join(" ");
        let git = |args: &[&str]| {
            Command::new("git")
                .args(args)
                .current_dir(workspace)
                .output()
                .ok()
                .filter(|o| o.status.success())
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        };
        let commit =
            match (git(&["rev-parse", "--short", "HEAD"]), git(&["status", "--porcelain", "--untracked-files=no"])) {
                (Some(hash), Some(changes)) if !changes.is_empty() => format!("{hash}+dirty"),
                (Some(hash), _) => hash,
                (None, _) => "unknown (not a git checkout)".into(),
            };
        Self {
            cpu_model,
            nproc: std::thread::available_parallelism().map_or(1, |n| n.get()),
            load_average,
            date_utc: utc_now(),
            commit,
        }
    }
}

/// The current UTC time as `YYYY-MM-DDTHH:MM:SSZ`.
fn utc_now() -> String {
    jiff::Timestamp::now().strftime("%Y-%m-%dT%H:%M:%SZ").to_string()
}

/// The workspace root and its target directory, as cargo sees them (honours
/// `CARGO_TARGET_DIR` and `build.target-dir`).
pub struct Layout {
    /// The workspace root.
    pub workspace: PathBuf,
    /// The target directory.
    pub target: PathBuf,
}

/// The cargo binary that runs this task (`cargo run` sets `CARGO`).
pub fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

impl Layout {
    /// Asks `cargo metadata`.
    pub fn from_cargo() -> Result<Self> {
        let output = Command::new(cargo())
            .args(["metadata", "--format-version", "1", "--no-deps"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()?;
        if !output.status.success() {
            return Err(format!("cargo metadata failed: {}", String::from_utf8_lossy(&output.stderr)).into());
        }
        let metadata: serde_json::Value = serde_json::from_slice(&output.stdout)?;
        let path = |key: &str| {
            metadata[key].as_str().map(PathBuf::from).ok_or_else(|| format!("cargo metadata gives no {key}"))
        };
        Ok(Self { workspace: path("workspace_root")?, target: path("target_directory")? })
    }
}
