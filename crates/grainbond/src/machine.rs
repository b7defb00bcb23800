//! What the machine offers a run.

/// The machine's physical memory (bytes), from `/proc/meminfo` (`MemTotal`); `None` where it
/// cannot be read (not Linux), and then no scene is refused for its size.
pub fn memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}
