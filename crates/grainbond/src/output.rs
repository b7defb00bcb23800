//! Files a run writes beside `series.csv` and `summary.json`: ParaView snapshots of
//! particles, bonds and walls, the broken-bond log, and the force-displacement plot.

mod snapshots;
mod wall_surface;

pub use snapshots::{GROUPS_FILE, Snapshots, WALLS_FILE, wall_frame};

use crate::run::{CompressionCurve, CompressionResult};
use crate::traction::{LoadCurve, TractionResult};
use crate::world::World;
use grainbond_bond::FailureMode;
use grainbond_io::{CsvValue, IoError, write_csv};
use std::path::{Path, PathBuf};

/// The name of a failure mode in files.
pub fn mode_name(mode: FailureMode) -> &'static str {
    match mode {
        FailureMode::Tension => "tension",
        FailureMode::Shear => "shear",
        FailureMode::Bending => "bending",
        FailureMode::Torsion => "torsion",
    }
}

/// Readies the output folder: removes the temporary files a killed run left there, and refuses
/// one that holds another run's outputs unless `force` (which removes them). A resume may write
/// into `own`, the folder of its checkpoint, whose outputs are its run's.
pub fn prepare_output(out: &Path, force: bool, own: Option<&Path>) -> Result<(), String> {
    let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    };
    remove_temporaries(out).map_err(|e| e.to_string())?;
    if own.is_some_and(|own| same(own, out)) {
        return Ok(());
    }
    let outputs = run_outputs(out).map_err(|e| e.to_string())?;
    if outputs.is_empty() {
        return Ok(());
    }
    if force {
        return remove_run_outputs(out).map_err(|e| e.to_string());
    }
    let names: Vec<String> =
        outputs.iter().take(4).map(|p| p.strip_prefix(out).unwrap_or(p).display().to_string()).collect();
    let more = if outputs.len() > 4 { format!(" and {} more", outputs.len() - 4) } else { String::new() };
    Err(format!(
        "{}: holds the outputs of another run ({}{more}); choose another --out, or pass --force to remove \
         grainbond's own files there (nothing else) first",
        out.display(),
        names.join(", ")
    ))
}

/// Writes `broken_bonds.csv`: one row per broken bond, in the order they broke.
pub fn write_broken_bonds(world: &World, path: &Path) -> Result<(), IoError> {
    let header = [
        "step",
        "time_s",
        "i",
        "j",
        "x_m",
        "y_m",
        "z_m",
        "mode",
        "g",
        "normal_n",
        "shear_n",
        "bending_nm",
        "torsion_nm",
        "damage",
    ];
    let broken = world.bonds.as_ref().map_or(&[][..], |b| &b.broken[..]);
    let rows = broken.iter().map(|b| -> Vec<CsvValue> {
        vec![
            b.step.into(),
            b.time.into(),
            b.i.0.into(),
            b.j.0.into(),
            b.position[0].into(),
            b.position[1].into(),
            b.position[2].into(),
            mode_name(b.mode).into(),
            b.g.into(),
            b.loads.normal.into(),
            b.loads.shear.into(),
            b.loads.bending.into(),
            b.loads.torsion.into(),
            b.damage.into(),
        ]
    });
    write_csv(path, &header, rows)
}

/// Writes `stem.svg` and `stem.png`: the force-displacement curve of a load stage with its
/// peak and residual marked.
pub fn write_force_plot(title: &str, curve: &LoadCurve, result: &TractionResult, stem: &Path) -> Result<(), IoError> {
    let chart = grainbond_io::force_displacement_chart(
        title,
        &curve.displacement,
        &curve.force,
        (result.displacement_at_peak_m, result.peak_force_n),
        result.residual_force_n,
    )?;
    grainbond_io::write_svg_and_png(&chart, stem)
}

/// Writes a compression stage's curve as CSV: strain, stress and, where measured, lateral
/// strain and confinement.
pub fn write_stress_strain(curve: &CompressionCurve, path: &Path) -> Result<(), IoError> {
    let lateral = curve.lateral_strain.len() == curve.strain.len();
    let confined = curve.confinement.len() == curve.strain.len();
    let mut header = vec!["axial_strain", "stress_pa"];
    header.extend(lateral.then_some("lateral_strain"));
    header.extend(confined.then_some("confinement_pa"));
    let rows = (0..curve.strain.len()).map(|k| {
        let mut row: Vec<CsvValue> = vec![curve.strain[k].into(), curve.stress[k].into()];
        row.extend(lateral.then(|| curve.lateral_strain[k].into()));
        row.extend(confined.then(|| curve.confinement[k].into()));
        row
    });
    write_csv(path, &header, rows)
}

/// Writes `stem.svg` and `stem.png`: a compression stage's stress against strain, its peak
/// marked.
pub fn write_stress_strain_plot(
    title: &str,
    curve: &CompressionCurve,
    result: &CompressionResult,
    stem: &Path,
) -> Result<(), IoError> {
    use grainbond_io::{Chart, Marker, Series, SeriesStyle};
    let mut chart = Chart::new(title, "axial strain (%)", "stress (kPa)");
    let points = curve.strain.iter().zip(&curve.stress).map(|(e, s)| (100.0 * e, 1e-3 * s)).collect();
    chart.series.push(Series::new("simulation", points, SeriesStyle::Line));
    let peak = format!("peak {:.4} kPa", 1e-3 * result.peak_stress_pa);
    chart.markers.push(Marker::new(peak, 100.0 * result.strain_at_peak, 1e-3 * result.peak_stress_pa));
    grainbond_io::write_svg_and_png(&chart, stem)
}

/// Whether `name` is one of the files a run writes into its output folder (`vtk/` holds the
/// ParaView ones): `summary.json`, `series.csv`, `broken_bonds.csv`, `checkpoint.ron`,
/// `force.svg`/`.png` and `force_<k>.svg`/`.png`, `stress_strain.csv`/`.svg`/`.png` and
/// `stress_strain_<k>.*`.
fn is_run_output(name: &str) -> bool {
    let numbered = |stem: &str, kind: &str| {
        stem == kind || stem.strip_prefix(kind).and_then(|s| s.strip_prefix('_')).is_some_and(is_number)
    };
    let plot = |stem: &str| numbered(stem, "force") || numbered(stem, "stress_strain");
    matches!(name, "summary.json" | "series.csv" | "broken_bonds.csv" | "checkpoint.ron")
        || name.strip_suffix(".svg").or_else(|| name.strip_suffix(".png")).is_some_and(plot)
        || name.strip_suffix(".csv").is_some_and(|stem| numbered(stem, "stress_strain"))
}

/// Whether `name` is one of the ParaView files a run writes into `vtk/`: the collections
/// `particles.pvd`, `bonds.pvd` and `wall_<k>.pvd`, their frames, and the legends.
fn is_snapshot(name: &str) -> bool {
    let frame = |stem: &str, kind: &str| stem.strip_prefix(kind).is_some_and(is_number);
    let wall_frame = |stem: &str| {
        stem.strip_prefix("wall_").and_then(|s| s.split_once('_')).is_some_and(|(k, n)| is_number(k) && is_number(n))
    };
    matches!(name, "particles.pvd" | "bonds.pvd" | GROUPS_FILE | WALLS_FILE)
        || name.strip_suffix(".pvd").is_some_and(|s| frame(s, "wall_"))
        || name.strip_suffix(".vtu").is_some_and(|s| frame(s, "particles_") || frame(s, "bonds_") || wall_frame(s))
}

fn is_number(text: &str) -> bool {
    !text.is_empty() && text.bytes().all(|b| b.is_ascii_digit())
}

/// Whether `name` is the temporary file an atomic write of one of a run's files leaves behind
/// when the process is killed outright: `.<file>.<tag>.tmp` ([`grainbond_io::TEMPORARY_TAG`]).
fn is_temporary(name: &str, own: fn(&str) -> bool) -> bool {
    let Some(inner) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else { return false };
    let Some((file, tag)) = inner.rsplit_once('.') else { return false };
    let tagged = tag.len() == grainbond_io::TEMPORARY_TAG && tag.chars().all(|c| c.is_ascii_alphanumeric());
    tagged && own(file)
}

/// The files of `dir` (and its `vtk/`) that `keep(name, own)` picks, `own` telling a run's
/// outputs of that folder.
fn files_in(dir: &Path, keep: impl Fn(&str, fn(&str) -> bool) -> bool) -> Result<Vec<PathBuf>, IoError> {
    let mut found = Vec::new();
    for (folder, own) in [(dir.to_path_buf(), is_run_output as fn(&str) -> bool), (dir.join("vtk"), is_snapshot)] {
        let entries = match std::fs::read_dir(&folder) {
            Ok(entries) => entries,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
            Err(source) => return Err(IoError::Io { path: folder, source }),
        };
        for entry in entries {
            let entry = entry.map_err(|source| IoError::Io { path: folder.clone(), source })?;
            let name = entry.file_name();
            if name.to_str().is_some_and(|name| keep(name, own)) && entry.path().is_file() {
                found.push(entry.path());
            }
        }
    }
    found.sort();
    Ok(found)
}

/// The outputs of a run that lie in `dir`, sorted (none if it does not exist).
pub fn run_outputs(dir: &Path) -> Result<Vec<PathBuf>, IoError> {
    files_in(dir, |name, own| own(name))
}

/// Removes the outputs of a run from `dir` (see [`run_outputs`]), its temporary files, and
/// `vtk/` if that leaves it empty; nothing else.
pub fn remove_run_outputs(dir: &Path) -> Result<(), IoError> {
    for path in files_in(dir, |name, own| own(name) || is_temporary(name, own))? {
        std::fs::remove_file(&path).map_err(|source| IoError::Io { path: path.clone(), source })?;
    }
    let vtk = dir.join("vtk");
    if std::fs::read_dir(&vtk).is_ok_and(|mut entries| entries.next().is_none()) {
        std::fs::remove_dir(&vtk).map_err(|source| IoError::Io { path: vtk, source })?;
    }
    Ok(())
}

/// Removes the temporary files that atomic writes of a run's outputs left in `dir` when an
/// earlier process was killed outright.
pub fn remove_temporaries(dir: &Path) -> Result<(), IoError> {
    for path in files_in(dir, is_temporary)? {
        std::fs::remove_file(&path).map_err(|source| IoError::Io { path: path.clone(), source })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_runs_own_files_are_told_from_others() {
        for own in ["summary.json", "series.csv", "force.png", "force_2.svg", "checkpoint.ron"] {
            assert!(is_run_output(own), "{own}");
        }
        for other in ["notes.txt", "force_x.svg", "force_.png", "summary.json.bak", "scene.ron"] {
            assert!(!is_run_output(other), "{other}");
        }
        assert!(is_snapshot("particles_00012.vtu") && is_snapshot("bonds.pvd") && !is_snapshot("mesh.vtu"));
        assert!(is_snapshot("wall_2.pvd") && is_snapshot("wall_2_00012.vtu") && is_snapshot("groups.csv"));
        assert!(!is_snapshot("wall_x.pvd") && !is_snapshot("wall_2_.vtu") && !is_snapshot("wall_2.vtu"));
        assert!(is_temporary(".checkpoint.ron.a7Kx02.tmp", is_run_output));
        assert!(!is_temporary(".checkpoint.ron.tmp", is_run_output));
        assert!(!is_temporary(".checkpoint.ron.a7-x02.tmp", is_run_output));
        assert!(!is_temporary(".notes.txt.a7Kx02.tmp", is_run_output));
    }

    #[test]
    fn removing_a_runs_outputs_leaves_everything_else() {
        let dir = tempfile::tempdir().unwrap();
        let vtk = dir.path().join("vtk");
        std::fs::create_dir(&vtk).unwrap();
        for file in ["summary.json", "force.png", ".series.csv.Zq81bT.tmp", "mine.txt", "vtk/bonds_00001.vtu"] {
            std::fs::write(dir.path().join(file), "x").unwrap();
        }
        let outputs = run_outputs(dir.path()).unwrap();
        assert_eq!(outputs.len(), 3, "{outputs:?}");
        remove_run_outputs(dir.path()).unwrap();
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, ["mine.txt"]);
    }
}
