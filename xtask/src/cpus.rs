//! The CPUs a benchmark runs on: how fast each one is now, and pinning runs to them.
//!
//! On a virtual machine the CPUs need not be equal: this project's 2-vCPU host has run one at
//! two thirds of the other's speed for an hour (a dense loop, each CPU alone: 38.8 against 56.6
//! Gflop/s), whatever ran on it. Unpinned, a 1-thread run and LAMMPS's run each land on either,
//! so their ratio swings by half; and no 2-thread run can be more than `1 + 2/3` times the
//! 1-thread run on the faster CPU. The paired rounds therefore measure every CPU at the start
//! of a round, pin both single-thread runs (grainbond's and LAMMPS's) to the fastest, and quote
//! the bound the CPUs set on 2 threads over 1: the sum of their speeds over the fastest's. The
//! loop stays in registers, so the bound is that of the cores' speeds alone: the caches and
//! memory the CPUs share with each other (and with other guests) can lower 2 threads further.
//!
//! Each CPU alone does not tell what two do together: the host may slow both while both work
//! (measured here: 50-53 Gflop/s each alone, 39 each at once, minutes after 52 at once). So a
//! round also measures the loop on every CPU at once, and quotes that bound too.
//!
//! Pinning sets this thread's affinity, which the processes it starts inherit; on systems
//! other than Linux nothing is measured or pinned. It calls `sched_setaffinity` itself because
//! a round pins to a set of CPUs (and back to all), which `core_affinity` (one core a thread)
//! cannot express.

use crate::Result;

/// Operations a speed measurement runs: about a fifth of a second on this project's host.
const SPEED_OPERATIONS: u64 = 2_000_000_000;

/// The CPUs this thread may run on, in increasing order.
#[cfg(target_os = "linux")]
pub fn allowed() -> Result<Vec<usize>> {
    // SAFETY: `set` is a plain bit set that sched_getaffinity fills; the size passed is its own.
    let set = unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        if libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set) != 0 {
            return Err(format!("sched_getaffinity: {}", std::io::Error::last_os_error()).into());
        }
        set
    };
    // SAFETY: `CPU_ISSET` reads the bit set filled above, for indices within its size.
    Ok((0..libc::CPU_SETSIZE as usize).filter(|&cpu| unsafe { libc::CPU_ISSET(cpu, &set) }).collect())
}

/// Restricts this thread, and every process it starts from now on, to `cpus`.
#[cfg(target_os = "linux")]
pub fn pin(cpus: &[usize]) -> Result<()> {
    // SAFETY: `set` is a plain bit set, filled by CPU_SET within its size, then passed with it.
    unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        for &cpu in cpus {
            libc::CPU_SET(cpu, &mut set);
        }
        if libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) != 0 {
            return Err(format!("sched_setaffinity {cpus:?}: {}", std::io::Error::last_os_error()).into());
        }
    }
    Ok(())
}

#[cfg(not(target_os = "linux"))]
pub fn allowed() -> Result<Vec<usize>> {
    Ok(Vec::new())
}

#[cfg(not(target_os = "linux"))]
pub fn pin(_cpus: &[usize]) -> Result<()> {
    Ok(())
}

/// The speed of each of `cpus` now, in operations per second: the same dense loop (eight
/// independent chains of multiplications and additions) pinned to each in turn. This thread
/// is left pinned to the last.
pub fn speeds(cpus: &[usize]) -> Result<Vec<f64>> {
    cpus.iter()
        .map(|&cpu| {
            pin(&[cpu])?;
            Ok(dense_loop_speed())
        })
        .collect()
}

/// The speed of each of `cpus` while all of them run the dense loop at once, one thread pinned
/// to each (operations per second). Below [`speeds`] where the host slows its CPUs when they
/// all work: it may run two vCPUs on the two hardware threads of one core, or lower their
/// clocks together. The calling thread's own pinning is left as it was.
pub fn speeds_together(cpus: &[usize]) -> Result<Vec<f64>> {
    let start_line = std::sync::Barrier::new(cpus.len());
    std::thread::scope(|scope| {
        let runs: Vec<_> = cpus
            .iter()
            .map(|&cpu| {
                let start_line = &start_line;
                scope.spawn(move || -> Result<f64> {
                    let pinned = pin(&[cpu]);
                    start_line.wait(); // pinned or not, every thread starts the loop together
                    pinned?;
                    Ok(dense_loop_speed())
                })
            })
            .collect();
        runs.into_iter().map(|run| run.join().map_err(|_| "a CPU speed thread panicked")?).collect()
    })
}

/// Operations per second of a dense floating-point loop on the calling thread.
fn dense_loop_speed() -> f64 {
    let start = std::time::Instant::now();
    let mut chains = std::hint::black_box([1.0f64; 8]);
    let (scale, shift) = std::hint::black_box((0.999_999_9, 1e-9));
    for _ in 0..SPEED_OPERATIONS / 16 {
        for x in &mut chains {
            *x = *x * scale + shift;
        }
    }
    std::hint::black_box(chains);
    SPEED_OPERATIONS as f64 / start.elapsed().as_secs_f64()
}

/// The most 2 threads can gain over 1 thread on the fastest of CPUs of `speeds` (any unit):
/// the two fastest's sum over the fastest; 2 for two equal CPUs.
pub fn thread_bound(speeds: &[f64]) -> Option<f64> {
    together_bound(speeds, speeds)
}

/// The most 2 threads can gain over 1 thread on the fastest CPU alone ([`speeds`]) when the
/// two CPUs run at their speeds together ([`speeds_together`]): the two fastest together
/// speeds' sum over the fastest alone; 1 for a single CPU.
pub fn together_bound(alone: &[f64], together: &[f64]) -> Option<f64> {
    let fastest_alone = alone.iter().copied().fold(0.0, f64::max);
    let mut fastest_first = together.to_vec();
    fastest_first.sort_by(|a, b| b.total_cmp(a));
    match fastest_first[..] {
        _ if fastest_alone <= 0.0 => None,
        [first, second, ..] => Some((first + second) / fastest_alone),
        [_] => Some(1.0),
        [] => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_equal_cpus_allow_twice_one_and_a_slower_second_less() {
        assert_eq!(thread_bound(&[5.0, 5.0]), Some(2.0));
        assert_eq!(thread_bound(&[3.0, 4.5]), Some(7.5 / 4.5));
        assert_eq!(thread_bound(&[2.0, 4.5, 3.0]), Some(7.5 / 4.5), "the two fastest of three");
        assert_eq!(thread_bound(&[4.5]), Some(1.0), "one CPU: no second thread to gain from");
        assert_eq!(thread_bound(&[]), None);
    }

    #[test]
    fn cpus_slowed_together_allow_less_than_alone() {
        assert_eq!(together_bound(&[5.0, 5.0], &[5.0, 5.0]), Some(2.0));
        assert_eq!(together_bound(&[5.0, 4.0], &[4.0, 3.5]), Some(1.5), "together 7.5 over the fastest alone");
        assert_eq!(together_bound(&[5.0, 4.0, 2.0], &[1.0, 4.0, 3.5]), Some(1.5), "the two fastest together");
        assert_eq!(together_bound(&[5.0], &[5.0]), Some(1.0));
        assert_eq!(together_bound(&[], &[]), None);
    }

    #[test]
    fn the_allowed_cpus_can_be_pinned_to_and_measured() {
        let cpus = allowed().unwrap();
        if cpus.is_empty() {
            return; // not Linux: nothing to pin
        }
        let speed = speeds(&cpus[..1]).unwrap();
        assert!(speed[0] > 1e7, "a CPU does at least 1e7 operations a second: {speed:?}");
        assert_eq!(allowed().unwrap(), cpus[..1], "pinned to the first CPU");
        pin(&cpus).unwrap();
        assert_eq!(allowed().unwrap(), cpus);
        let together = speeds_together(&cpus).unwrap();
        assert_eq!(together.len(), cpus.len());
        assert!(together.iter().all(|&s| s > 1e7), "every CPU counted at once: {together:?}");
        assert_eq!(allowed().unwrap(), cpus, "the caller's pinning is left alone");
    }
}
