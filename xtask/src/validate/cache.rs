//! Reusing and resuming long runs: a run folder is valid for one engine source state and one
//! scene, identified by a key stored beside the results.

use std::path::Path;
use std::process::Command;

/// FNV-1a, 64 bit: a hash that stays the same across Rust releases and machines.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &b| (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// The engine's source state: the committed trees of the engine (`crates/`, the manifests,
/// `data/`, by git object id, so a commit elsewhere keeps finished runs valid) plus a hash of
/// their uncommitted changes, untracked files included. `None` without git.
pub fn engine_key(workspace: &Path) -> Option<String> {
    let git = |args: &[&str]| {
        let output = Command::new("git").args(args).current_dir(workspace).output().ok()?;
        output.status.success().then_some(output.stdout)
    };
    let paths = ["crates", "Cargo.toml", "Cargo.lock", "data"];
    let objects: Vec<String> = paths.iter().map(|p| format!("HEAD:{p}")).collect();
    let trees = git(&[&["rev-parse"][..], &objects.iter().map(String::as_str).collect::<Vec<_>>()[..]].concat())?;
    let mut changes = git(&[&["diff", "HEAD", "--"][..], &paths[..]].concat())?;
    let untracked = git(&[&["ls-files", "--others", "--exclude-standard", "--"][..], &paths[..]].concat())?;
    for file in String::from_utf8_lossy(&untracked).lines() {
        changes.extend_from_slice(file.as_bytes());
        changes.extend(std::fs::read(workspace.join(file)).unwrap_or_default());
    }
    Some(format!("{:016x}-{:016x}", fnv1a(&trees), fnv1a(&changes)))
}

/// The key of one run: the engine state and a hash of what it runs (serialised as JSON).
pub fn run_key(engine_key: &str, what: &impl serde::Serialize) -> crate::Result<String> {
    Ok(format!("{engine_key}-{:016x}", fnv1a(&serde_json::to_vec(what)?)))
}

/// True if `dir` holds results made under `key`.
pub fn matches(dir: &Path, key: &str) -> bool {
    std::fs::read_to_string(dir.join("key.txt")).is_ok_and(|k| k.trim() == key)
}

/// Empties `dir` and marks it as holding results of `key` (or of nothing reusable).
pub fn claim(dir: &Path, key: Option<&str>) -> crate::Result<()> {
    if dir.exists() {
        std::fs::remove_dir_all(dir)?;
    }
    std::fs::create_dir_all(dir)?;
    if let Some(key) = key {
        std::fs::write(dir.join("key.txt"), key)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::fnv1a;

    #[test]
    fn fnv1a_matches_the_reference_values() {
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
