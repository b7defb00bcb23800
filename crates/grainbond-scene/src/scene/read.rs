//! Reading a scene: RON text or a file to a checked [`Scene`], the bond strength files it
//! names, and the parse errors that quote the text where it went wrong.

use crate::SceneError;
use crate::scene::Scene;
use grainbond_geom::math::Real;
use std::path::Path;

impl Scene {
    /// Reads a scene from RON text; `file` names it in errors (it becomes its
    /// [`source`](Self::source)), and data files it names are read relative to the current
    /// directory.
    pub fn from_ron(text: &str, file: &str) -> Result<Scene, SceneError> {
        Self::from_ron_in(text, file, Path::new("."))
    }

    /// Reads a scene from RON text whose data files lie relative to `base`; `file` names it in
    /// errors.
    pub fn from_ron_in(text: &str, file: &str, base: &Path) -> Result<Scene, SceneError> {
        let mut scene: Scene = ron::from_str(text).map_err(|e| parse_error(text, file, &e))?;
        scene.set_source(file);
        scene.load_imports(base)?;
        scene.validate()?;
        scene.load_strength_files(base)?;
        Ok(scene)
    }

    /// Reads and checks a scene file; its path becomes the scene's [`source`](Self::source).
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::Read { file: file.clone(), reason: e.to_string() })?;
        Self::from_ron_in(&text, &file, path.parent().unwrap_or(Path::new(".")))
    }

    /// Replaces the strength of every bond material that names a `bond_strength_file` by
    /// the values of that file.
    fn load_strength_files(&mut self, base: &Path) -> Result<(), SceneError> {
        let origin = self.origin();
        for (name, material) in &mut self.materials {
            let (Some(path), Some(bond)) = (&material.bond_strength_file, &mut material.bond) else {
                continue;
            };
            let path = base.join(path);
            let field = format!("materials.{name}.bond_strength_file");
            let invalid = |reason: String| SceneError::Invalid { file: origin.clone(), field: field.clone(), reason };
            let text = std::fs::read_to_string(&path).map_err(|e| invalid(format!("{}: {e}", path.display())))?;
            let mut values = Vec::new();
            for (k, line) in text.lines().enumerate() {
                let line = line.split('#').next().unwrap_or("").trim();
                if line.is_empty() {
                    continue;
                }
                let value: Real = line
                    .parse()
                    .map_err(|_| invalid(format!("{}:{}: `{line}` is not a number", path.display(), k + 1)))?;
                if !(value > 0.0 && value.is_finite()) {
                    return Err(invalid(format!(
                        "{}:{}: a strength must be positive and finite (got {value:?})",
                        path.display(),
                        k + 1
                    )));
                }
                values.push(value);
            }
            if values.is_empty() {
                return Err(invalid(format!("{}: no strength values", path.display())));
            }
            bond.strength = grainbond_bond::StrengthDistribution::Samples { values };
        }
        Ok(())
    }
}

/// The longest excerpt of the text a parse error quotes, in characters either side of the
/// error's column.
const EXCERPT_REACH: usize = 30;

/// A parse error of `text` read as `file`, quoting the text at the error's position: ron's
/// messages (e.g. "Integer is out of bounds") name no field.
pub(crate) fn parse_error(text: &str, file: &str, error: &ron::error::SpannedError) -> SceneError {
    let (line, column) = (error.span.start.line, error.span.start.col);
    let reason = match excerpt(text, line, column) {
        Some(quote) => format!("{} (at `{quote}`)", error.code),
        None if blank_from(text, line, column) => format!("{} (at the end of the text)", error.code),
        None => error.code.to_string(),
    };
    SceneError::Parse { file: file.to_string(), line, column, reason }
}

/// Whether nothing but white space follows `line`:`column` (1-based) in `text`.
fn blank_from(text: &str, line: usize, column: usize) -> bool {
    let mut rows = text.lines().skip(line.saturating_sub(1));
    let here = rows.next().is_none_or(|row| row.chars().skip(column.saturating_sub(1)).all(char::is_whitespace));
    here && rows.all(|row| row.trim().is_empty())
}

/// The text of `line` around `column` (both 1-based, the column in characters), trimmed, at
/// most [`EXCERPT_REACH`] characters either side (`...` where cut); `None` where the line is
/// blank or past the end of the text.
fn excerpt(text: &str, line: usize, column: usize) -> Option<String> {
    let row: Vec<char> = text.lines().nth(line.checked_sub(1)?)?.chars().collect();
    let at = column.saturating_sub(1).min(row.len());
    let (from, to) = (at.saturating_sub(EXCERPT_REACH), (at + EXCERPT_REACH).min(row.len()));
    let piece: String = row[from..to].iter().collect();
    let piece = piece.trim().trim_end_matches(',').trim_end();
    if piece.is_empty() {
        return None;
    }
    let (open, close) = (if from > 0 { "..." } else { "" }, if to < row.len() { "..." } else { "" });
    Some(format!("{open}{piece}{close}"))
}
