//! JSON files (run parameters, summaries, results) written pretty-printed and atomically.

mod finite_check;

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use crate::IoError;
use crate::atomic::write_atomically;
use finite_check::{CheckError, find_non_finite};

/// Serialises `value` as pretty-printed JSON (two-space indent, trailing newline) to `path`,
/// atomically.
///
/// `serde_json` silently turns NaN and infinity into `null`; this function walks the value
/// first and refuses instead, with an [`IoError::Invalid`] naming the file and the location
/// of the value (e.g. `particles[3].radius`). Other serialisation failures (a map with
/// non-string keys, a failing `Serialize` impl) give [`IoError::Json`].
///
/// ```
/// use serde::Serialize;
///
/// #[derive(Serialize)]
/// struct Summary {
///     peak_force_n: f64,
///     broken_bonds: u32,
/// }
///
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("summary.json");
/// grainbond_io::write_json(&path, &Summary { peak_force_n: 12.5, broken_bonds: 3 }).unwrap();
/// let text = std::fs::read_to_string(&path).unwrap();
/// assert_eq!(text, "{\n  \"peak_force_n\": 12.5,\n  \"broken_bonds\": 3\n}\n");
///
/// let err = grainbond_io::write_json(&path, &Summary { peak_force_n: f64::NAN, broken_bonds: 3 })
///     .unwrap_err();
/// assert!(err.to_string().contains("peak_force_n"));
/// ```
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), IoError> {
    let json_error = |source| IoError::Json { path: path.to_path_buf(), source };
    match find_non_finite(value) {
        Ok(()) => {}
        Err(CheckError::NonFinite { location, value }) => {
            return Err(IoError::Invalid {
                path: path.to_path_buf(),
                reason: format!("{location} has non-finite value {value}, which JSON cannot represent"),
            });
        }
        Err(CheckError::Custom(message)) => {
            return Err(json_error(serde::ser::Error::custom(message)));
        }
    }
    let mut bytes = serde_json::to_vec_pretty(value).map_err(json_error)?;
    bytes.push(b'\n');
    write_atomically(path, |w: &mut dyn Write| w.write_all(&bytes))
}
