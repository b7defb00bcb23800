//! The embedded font: DejaVu Sans from the `dejavu` crate, registered once with plotters'
//! `ab_glyph` text support.

use std::path::Path;
use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

use crate::IoError;

/// The font family every chart uses; registering under the generic name also covers the
/// plotters defaults (tick labels, legend).
pub(super) const FAMILY: &str = "sans-serif";

/// Registers DejaVu Sans (regular and bold) as [`FAMILY`], once per process.
pub(super) fn ensure_registered(path: &Path) -> Result<(), IoError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && register_font(FAMILY, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(IoError::Render {
            path: path.to_path_buf(),
            reason: "the embedded DejaVu Sans font could not be parsed".to_owned(),
        })
    }
}
