//! Runs a target over mutants of base inputs and classifies what each case did.
//!
//! A case is identified by its base's name, the seed and its index ([`CaseId`], written
//! `base@seed:index`) and is made again alone by [`mutate::mutant`] from those. Each runs on a
//! worker thread of its own, in a one-thread rayon pool of its own (so that a case stuck in a
//! parallel loop holds no thread another case needs), under [`std::panic::catch_unwind`], and
//! is waited for at most its bound: one still running then is [`Outcome::Hung`] and its thread
//! is left behind (it cannot be stopped in process; [`run_in_process`] therefore stops after a
//! few). Panics are recorded, not printed, by the hook [`PanicCapture`] installs. Aborts (a
//! failed allocation, a stack overflow) end the process and cannot be seen from inside it: the
//! caller that wants them runs cases in a child process (`cargo xtask fuzz`).

use super::mutate;
use super::targets::{check_scene, resume_checkpoint};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::panic::{AssertUnwindSafe, PanicHookInfo};
use std::sync::mpsc;
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

/// The seed of `tests/fuzz.rs` and of `cargo xtask fuzz` unless told otherwise.
pub const DEFAULT_SEED: u64 = 20_240_611;

/// Which command a base input feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Target {
    /// `grainbond check` on a scene ([`check_scene`]).
    Check,
    /// `grainbond resume` on a checkpoint ([`resume_checkpoint`]).
    Resume,
}

impl Target {
    /// Runs the command on `text`.
    pub fn run(self, text: &str) -> Result<String, String> {
        match self {
            Target::Check => check_scene(text),
            Target::Resume => resume_checkpoint(text),
        }
    }
}

/// A base input: the text mutants are made from.
#[derive(Clone, Debug)]
pub struct Base {
    /// Its name in case ids: `bouncing_bead.ron`, `single_bond.mid.checkpoint`.
    pub name: String,
    /// The command it feeds.
    pub target: Target,
    /// The text.
    pub text: String,
}

/// A case: mutant `index` of base `base` under `seed`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct CaseId {
    /// The base's name.
    pub base: String,
    /// The run's seed.
    pub seed: u64,
    /// The mutant's index.
    pub index: u64,
}

impl fmt::Display for CaseId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}@{}:{}", self.base, self.seed, self.index)
    }
}

impl std::str::FromStr for CaseId {
    type Err = String;

    /// Reads `base@seed:index`.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}` is not a case id (base@seed:index)");
        let (base, rest) = s.rsplit_once('@').ok_or_else(bad)?;
        let (seed, index) = rest.split_once(':').ok_or_else(bad)?;
        Ok(CaseId {
            base: base.to_string(),
            seed: seed.parse().map_err(|_| bad())?,
            index: index.parse().map_err(|_| bad())?,
        })
    }
}

/// What a case did.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Outcome {
    /// The command printed its result, all numbers finite.
    Accepted,
    /// The command refused the input; the first line of its message.
    Refused(String),
    /// The command refused the input with an empty message: a silent error.
    EmptyRefusal,
    /// The command printed a NaN or infinite value; the line that shows it.
    NonFinite(String),
    /// The command panicked.
    Panicked {
        /// The panic's message.
        message: String,
        /// Where it panicked (`file:line:column`).
        location: String,
    },
    /// The command was still running after the bound (milliseconds).
    Hung(u64),
    /// The process running the case died (seen only from a parent process); how.
    Aborted(String),
}

/// The classes of [`Outcome`], for tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Class {
    /// [`Outcome::Accepted`].
    Accepted,
    /// [`Outcome::Refused`].
    Refused,
    /// [`Outcome::EmptyRefusal`].
    EmptyRefusal,
    /// [`Outcome::NonFinite`].
    NonFinite,
    /// [`Outcome::Panicked`].
    Panicked,
    /// [`Outcome::Hung`].
    Hung,
    /// [`Outcome::Aborted`].
    Aborted,
}

impl Class {
    /// Every class, in table order.
    pub const ALL: [Class; 7] = [
        Class::Accepted,
        Class::Refused,
        Class::EmptyRefusal,
        Class::NonFinite,
        Class::Panicked,
        Class::Hung,
        Class::Aborted,
    ];

    /// Its name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Class::Accepted => "accepted",
            Class::Refused => "refused",
            Class::EmptyRefusal => "empty refusal",
            Class::NonFinite => "NaN/inf in output",
            Class::Panicked => "panicked",
            Class::Hung => "hung",
            Class::Aborted => "aborted",
        }
    }

    /// Whether a case of this class is a failure: anything but an answer (a result with
    /// finite numbers, or a refusal that says why).
    pub fn is_failure(self) -> bool {
        !matches!(self, Class::Accepted | Class::Refused)
    }
}

impl Outcome {
    /// Its class.
    pub fn class(&self) -> Class {
        match self {
            Outcome::Accepted => Class::Accepted,
            Outcome::Refused(_) => Class::Refused,
            Outcome::EmptyRefusal => Class::EmptyRefusal,
            Outcome::NonFinite(_) => Class::NonFinite,
            Outcome::Panicked { .. } => Class::Panicked,
            Outcome::Hung(_) => Class::Hung,
            Outcome::Aborted(_) => Class::Aborted,
        }
    }

    /// Classifies what a command returned. Only a result is scanned for non-finite numbers: a
    /// refusal may well quote the NaN it refuses.
    pub fn of(result: &Result<String, String>) -> Outcome {
        match result {
            Ok(printed) => {
                non_finite_line(printed).map_or(Outcome::Accepted, |line| Outcome::NonFinite(line.to_string()))
            }
            Err(message) if message.trim().is_empty() => Outcome::EmptyRefusal,
            Err(message) => Outcome::Refused(message.lines().next().unwrap_or_default().to_string()),
        }
    }
}

/// The first line of `printed` with a word `NaN` or `inf` (as Rust formats non-finite floats),
/// words being runs of letters and digits.
pub fn non_finite_line(printed: &str) -> Option<&str> {
    printed.lines().find(|line| line.split(|c: char| !c.is_alphanumeric()).any(|word| word == "NaN" || word == "inf"))
}

/// One case's record.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Record {
    /// The case.
    pub id: CaseId,
    /// Its mutations, described.
    pub mutations: Vec<String>,
    /// What it did.
    pub outcome: Outcome,
    /// How long it ran (ms; the bound for a hang).
    pub millis: u64,
}

/// A panic the hook saw: message and location.
#[derive(Clone, Debug)]
struct SeenPanic {
    message: String,
    location: String,
}

/// The first panic since the case in progress started.
static SEEN_PANIC: Mutex<Option<SeenPanic>> = Mutex::new(None);

/// Held by whoever has the panic hook installed: one capture at a time per process.
static CAPTURE: Mutex<()> = Mutex::new(());

/// The previous panic hook's type.
type Hook = Box<dyn Fn(&PanicHookInfo<'_>) + Sync + Send + 'static>;

/// While alive, panics are recorded for the case in progress instead of printed; dropping it
/// puts the previous hook back. Only one exists at a time in a process (a second
/// [`PanicCapture::install`] waits for the first to drop), since the hook is the process's.
pub struct PanicCapture {
    previous: Option<Hook>,
    _exclusive: MutexGuard<'static, ()>,
}

impl PanicCapture {
    /// Installs the recording hook, waiting for any other capture to end first.
    pub fn install() -> PanicCapture {
        let exclusive = CAPTURE.lock().unwrap_or_else(PoisonError::into_inner);
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(record_panic));
        PanicCapture { previous: Some(previous), _exclusive: exclusive }
    }
}

impl Drop for PanicCapture {
    fn drop(&mut self) {
        // Hooks cannot be changed from a panicking thread; a test failing under the capture
        // leaves the recording hook in place, which then records nothing anyone reads.
        if let Some(previous) = self.previous.take().filter(|_| !std::thread::panicking()) {
            let _ = std::panic::take_hook();
            std::panic::set_hook(previous);
        }
    }
}

/// The hook: keeps the first panic of the case in progress.
fn record_panic(info: &PanicHookInfo<'_>) {
    let location = info.location().map_or_else(|| "unknown location".to_string(), ToString::to_string);
    let message = payload_message(info.payload());
    let mut seen = SEEN_PANIC.lock().unwrap_or_else(PoisonError::into_inner);
    seen.get_or_insert(SeenPanic { message, location });
}

/// A panic payload's message, if it is text.
fn payload_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(a panic payload that is not text)".to_string())
}

/// Takes the panic recorded since the last call.
fn take_seen_panic() -> Option<SeenPanic> {
    SEEN_PANIC.lock().unwrap_or_else(PoisonError::into_inner).take()
}

/// The stack of a case's thread: the main thread's on Linux, where `grainbond check` runs.
const CASE_STACK_BYTES: usize = 8 << 20;

/// How a bounded run of a target ended.
enum Ending {
    /// The target returned.
    Returned(Result<String, String>),
    /// The target panicked; the payload's message.
    Panicked(String),
    /// The target was still running at the bound (its thread is left behind).
    StillRunning,
}

/// Runs `target` on `text` on a worker thread, in a one-thread rayon pool of its own, under
/// `catch_unwind`, and waits at most `bound`; `Err` if the threads cannot be started.
fn run_bounded(target: Target, text: String, bound: Duration) -> Result<Ending, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .stack_size(CASE_STACK_BYTES)
        .build()
        .map_err(|e| format!("cannot start a fuzz case's pool: {e}"))?;
    let (send, receive) = mpsc::channel();
    std::thread::Builder::new()
        .name("fuzz-case".into())
        .stack_size(CASE_STACK_BYTES)
        .spawn(move || {
            let result = std::panic::catch_unwind(AssertUnwindSafe(|| pool.install(|| target.run(&text))));
            let _ = send.send(match result {
                Ok(returned) => Ending::Returned(returned),
                Err(payload) => Ending::Panicked(payload_message(payload.as_ref())),
            });
        })
        .map_err(|e| format!("cannot start a fuzz case's thread: {e}"))?;
    Ok(match receive.recv_timeout(bound) {
        Ok(ending) => ending,
        Err(mpsc::RecvTimeoutError::Timeout) => Ending::StillRunning,
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            Ending::Panicked("the case's thread ended without an answer".into())
        }
    })
}

/// Makes and runs case `index` of `base` under `seed`, bounded by `bound`; the capture proves
/// panics are being recorded. `Err` if the case's threads cannot be started.
pub fn run_case(
    _capture: &PanicCapture,
    base: &Base,
    seed: u64,
    index: u64,
    bound: Duration,
) -> Result<Record, String> {
    let id = CaseId { base: base.name.clone(), seed, index };
    let mutant = mutate::mutant(&base.text, seed, index);
    take_seen_panic();
    let started = Instant::now();
    let outcome = match run_bounded(base.target, mutant.text, bound)? {
        Ending::StillRunning => Outcome::Hung(bound.as_millis() as u64),
        Ending::Returned(result) => Outcome::of(&result),
        Ending::Panicked(payload) => {
            let seen = take_seen_panic().unwrap_or(SeenPanic { message: payload, location: "unknown location".into() });
            Outcome::Panicked { message: seen.message, location: seen.location }
        }
    };
    Ok(Record { id, mutations: mutant.mutations, outcome, millis: started.elapsed().as_millis() as u64 })
}

/// The cases of a run of `count` mutants over `bases`, in order: base `k % n`, index `k / n`,
/// so that every base gets its share and a longer run extends a shorter one (no case without
/// bases).
pub fn plan(bases: &[Base], count: usize) -> impl Iterator<Item = (&Base, u64)> {
    (0..if bases.is_empty() { 0 } else { count }).map(move |k| (&bases[k % bases.len()], (k / bases.len()) as u64))
}

/// The records of a run in this process, and how many planned cases it left out.
#[derive(Debug)]
pub struct InProcessRun {
    /// One record per case run, in plan order.
    pub records: Vec<Record>,
    /// Cases not run because the run stopped after too many hangs.
    pub not_run: usize,
}

/// Runs `count` mutants of `bases` under `seed` in this process, each bounded by `bound`.
/// Stops after `max_hangs` hangs: every hung case keeps a thread busy for the rest of the
/// process, and later cases would then be timed on a busier machine. `Err` if a case's
/// threads cannot be started.
pub fn run_in_process(
    bases: &[Base],
    count: usize,
    seed: u64,
    bound: Duration,
    max_hangs: usize,
) -> Result<InProcessRun, String> {
    let capture = PanicCapture::install();
    let mut records = Vec::new();
    let mut hangs = 0;
    for (base, index) in plan(bases, count) {
        if hangs >= max_hangs {
            break;
        }
        let record = run_case(&capture, base, seed, index, bound)?;
        hangs += usize::from(record.outcome.class() == Class::Hung);
        records.push(record);
    }
    Ok(InProcessRun { not_run: count - records.len(), records })
}

/// Limits this process's address space to `bytes` (Unix), so that a case asking for an
/// absurd amount of memory fails its allocation (an abort) instead of pushing the machine
/// into swap or the out-of-memory killer; a no-op elsewhere.
#[allow(unsafe_code, reason = "setrlimit through libc")]
pub fn limit_address_space(bytes: u64) -> Result<(), String> {
    #[cfg(unix)]
    {
        let limit = libc::rlimit { rlim_cur: bytes as libc::rlim_t, rlim_max: libc::RLIM_INFINITY };
        // SAFETY: setrlimit reads the struct we pass and nothing else.
        if unsafe { libc::setrlimit(libc::RLIMIT_AS, &limit) } != 0 {
            return Err(format!("setrlimit(RLIMIT_AS, {bytes}): {}", std::io::Error::last_os_error()));
        }
    }
    #[cfg(not(unix))]
    let _ = bytes;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_ids_read_back() {
        let id = CaseId { base: "a@b.ron".into(), seed: 7, index: 12 };
        assert_eq!(id.to_string().parse::<CaseId>(), Ok(id));
        assert!("nope".parse::<CaseId>().is_err());
    }

    #[test]
    fn only_results_are_scanned_for_non_finite_numbers() {
        assert_eq!(
            Outcome::of(&Ok("mass 1.0e0 kg\ncritical NaN s".into())),
            Outcome::NonFinite("critical NaN s".into())
        );
        assert_eq!(Outcome::of(&Ok("min inf kg".into())).class(), Class::NonFinite);
        assert_eq!(Outcome::of(&Ok("information 1e3".into())), Outcome::Accepted);
        assert_eq!(
            Outcome::of(&Err("radius NaN is not positive\nmore".into())),
            Outcome::Refused("radius NaN is not positive".into())
        );
        assert_eq!(Outcome::of(&Err(" \n".into())), Outcome::EmptyRefusal);
    }

    #[test]
    fn panics_are_caught_with_their_location() {
        let capture = PanicCapture::install();
        take_seen_panic();
        let result = std::panic::catch_unwind(|| panic!("boom {}", 1));
        assert!(result.is_err());
        let seen = take_seen_panic().expect("the hook saw it");
        assert_eq!(seen.message, "boom 1");
        assert!(seen.location.contains("harness.rs"), "{}", seen.location);
        drop(capture);
    }

    #[test]
    fn a_garbage_scene_is_refused_in_bound() {
        let capture = PanicCapture::install();
        let base = Base { name: "garbage".into(), target: Target::Check, text: "Scene(".into() };
        let record = run_case(&capture, &base, 1, 0, Duration::from_secs(10)).unwrap();
        assert_eq!(record.outcome.class(), Class::Refused, "{record:?}");
    }
}
