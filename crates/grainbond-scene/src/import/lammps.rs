//! Reading a LAMMPS data file (`read_data` format) of spherical atoms: its `Atoms` (styles
//! `sphere` and `bpm/sphere`), `Velocities` and `Bonds` sections, each refusal naming the file,
//! the line, the column and the value.

use super::{Imported, ImportedParticle};
use crate::scene::MotionSpec;
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use std::collections::HashMap;

/// The columns of the `Atoms` section of a style, before the optional image flags.
fn atom_columns(style: &str) -> Option<&'static [&'static str]> {
    match style {
        "sphere" => Some(&["atom-ID", "atom-type", "diameter", "density", "x", "y", "z"]),
        "bpm/sphere" => Some(&["atom-ID", "molecule-ID", "atom-type", "diameter", "density", "x", "y", "z"]),
        _ => None,
    }
}

/// A data line: its number (1-based) and its fields.
struct Line<'a> {
    number: usize,
    fields: Vec<&'a str>,
}

/// A section: its keyword, the comment of its keyword line, and its data lines.
struct Section<'a> {
    keyword: &'a str,
    comment: &'a str,
    number: usize,
    lines: Vec<Line<'a>>,
}

/// The header's counts (`N atoms`, `N bonds`) and the sections.
fn split(text: &str) -> (HashMap<&str, (usize, &str)>, Vec<Section<'_>>) {
    let (mut header, mut sections) = (HashMap::new(), Vec::<Section>::new());
    // The first line is the title.
    for (k, raw) in text.lines().enumerate().skip(1) {
        let (content, comment) = raw.split_once('#').unwrap_or((raw, ""));
        let content = content.trim();
        if content.is_empty() {
            continue;
        }
        if content.starts_with(|c: char| c.is_ascii_alphabetic()) {
            sections.push(Section { keyword: content, comment: comment.trim(), number: k + 1, lines: Vec::new() });
        } else if let Some(section) = sections.last_mut() {
            section.lines.push(Line { number: k + 1, fields: content.split_whitespace().collect() });
        } else if let Some((count, keyword)) = content.split_once(char::is_whitespace) {
            header.insert(keyword.trim(), (k + 1, count));
        }
    }
    (header, sections)
}

/// One data line read against its columns.
struct Row<'a> {
    line: &'a Line<'a>,
    columns: &'a [&'a str],
    at: String,
}

impl Row<'_> {
    fn bad(&self, c: usize, reason: &str) -> String {
        format!("{}: column {} (`{}`): `{}` {reason}", self.at, c + 1, self.columns[c], self.line.fields[c])
    }

    fn integer(&self, c: usize) -> Result<u32, String> {
        self.line.fields[c].parse().map_err(|_| self.bad(c, &format!("is not an integer from 0 to {}", u32::MAX)))
    }

    fn number(&self, c: usize) -> Result<Real, String> {
        let value: Real = self.line.fields[c].parse().map_err(|_| self.bad(c, "is not a number"))?;
        match value.is_finite() {
            true => Ok(value),
            false => Err(self.bad(c, "is not finite")),
        }
    }

    fn vector(&self, c: usize) -> Result<Vector, String> {
        Ok(Vector::new(self.number(c)?, self.number(c + 1)?, self.number(c + 2)?))
    }
}

/// The rows of `section`, each of `columns.len()` fields (or `extra` more where `extra` is
/// given), read as `file:line`.
fn section_rows<'a>(
    section: &'a Section<'a>,
    columns: &'a [&'a str],
    extra: Option<usize>,
    file: &str,
) -> Result<Vec<Row<'a>>, String> {
    section
        .lines
        .iter()
        .map(|line| {
            let at = format!("{file}:{}", line.number);
            let n = line.fields.len();
            if n == columns.len() || extra.is_some_and(|e| n == columns.len() + e) {
                return Ok(Row { line, columns, at });
            }
            let accepted = match extra {
                Some(e) => format!("{} or {} (with image flags)", columns.len(), columns.len() + e),
                None => columns.len().to_string(),
            };
            Err(format!(
                "{at}: {n} fields in the {} section (accepted: {accepted}: {})",
                section.keyword,
                columns.join(" ")
            ))
        })
        .collect()
}

/// The count the header gives for `keyword` (`atoms`, `bonds`), if it gives one.
fn count(header: &HashMap<&str, (usize, &str)>, keyword: &str, file: &str) -> Result<Option<usize>, String> {
    header
        .get(keyword)
        .map(|(line, n)| n.parse().map_err(|_| format!("{file}:{line}: `{n} {keyword}`: `{n}` is not a count")))
        .transpose()
}

/// That `section` holds as many lines as the header says of `keyword`.
fn check_count(section: &Section, expected: Option<usize>, keyword: &str, file: &str) -> Result<(), String> {
    match expected {
        Some(n) if n != section.lines.len() => Err(format!(
            "{file}:{}: the {} section holds {} lines, where the header gives {n} {keyword}",
            section.number,
            section.keyword,
            section.lines.len()
        )),
        _ => Ok(()),
    }
}

/// Reads a data file (`file` names it in errors), each atom of the material `material(type)`.
/// Also gives each particle's line and density.
pub(super) fn read_data(
    text: &str,
    file: &str,
    material: &dyn Fn(u32) -> String,
) -> Result<(Imported, Vec<(usize, Real)>), String> {
    let (header, sections) = split(text);
    let find = |name: &str| sections.iter().find(|s| s.keyword == name);
    let Some(atoms) = find("Atoms") else {
        return Err(format!("{file}: no Atoms section"));
    };
    let columns = atom_columns(atoms.comment).ok_or_else(|| {
        format!(
            "{file}:{}: `Atoms # {}`: the style comment must name `sphere` or `bpm/sphere`, whose columns are read",
            atoms.number, atoms.comment
        )
    })?;
    check_count(atoms, count(&header, "atoms", file)?, "atoms", file)?;
    let shift = columns.len() - 7;
    let (mut particles, mut lines): (Vec<ImportedParticle>, Vec<(usize, Real)>) = (Vec::new(), Vec::new());
    let mut index = HashMap::new();
    for row in section_rows(atoms, columns, Some(3), file)? {
        let id = ParticleId(row.integer(0)?);
        if let Some(first) = index.insert(id, particles.len()) {
            return Err(format!("{}: atom {id} is given twice (first at line {})", row.at, lines[first].0));
        }
        for c in columns.len()..row.line.fields.len() {
            if row.line.fields[c] != "0" {
                return Err(format!(
                    "{}: image flag {}: `{}`: the run has no periodic box (accepted: 0)",
                    row.at,
                    c + 1 - columns.len(),
                    row.line.fields[c]
                ));
            }
        }
        let atom_type = row.integer(1 + shift)?;
        let diameter = row.number(2 + shift)?;
        particles.push(ImportedParticle {
            id,
            position: row.vector(4 + shift)?,
            radius: 0.5 * diameter,
            material: material(atom_type),
            group: None,
            motion: MotionSpec::Free,
            velocity: Vector::zeros(),
            spin: Vector::zeros(),
        });
        lines.push((row.line.number, row.number(3 + shift)?));
    }
    if let Some(velocities) = find("Velocities") {
        let columns = ["atom-ID", "vx", "vy", "vz", "wx", "wy", "wz"];
        let mut seen = vec![false; particles.len()];
        for row in section_rows(velocities, &columns, None, file)? {
            let id = ParticleId(row.integer(0)?);
            let k = *index.get(&id).ok_or_else(|| row.bad(0, "is not an atom of the Atoms section"))?;
            if std::mem::replace(&mut seen[k], true) {
                return Err(format!("{}: the velocity of atom {id} is given twice", row.at));
            }
            particles[k].velocity = row.vector(1)?;
            particles[k].spin = row.vector(4)?;
        }
    }
    let mut bonds = Vec::new();
    if let Some(section) = find("Bonds") {
        check_count(section, count(&header, "bonds", file)?, "bonds", file)?;
        let columns = ["bond-ID", "bond-type", "atom-1", "atom-2"];
        let mut seen = HashMap::new();
        for row in section_rows(section, &columns, None, file)? {
            let (i, j) = (ParticleId(row.integer(2)?), ParticleId(row.integer(3)?));
            for (c, id) in [(2, i), (3, j)] {
                if !index.contains_key(&id) {
                    return Err(row.bad(c, "is not an atom of the Atoms section"));
                }
            }
            if i == j {
                return Err(format!("{}: the bond {i}-{j} bonds an atom to itself", row.at));
            }
            let pair = [i.min(j), i.max(j)];
            if let Some(first) = seen.insert(pair, row.line.number) {
                return Err(format!("{}: the bond {i}-{j} is given twice (first at line {first})", row.at));
            }
            bonds.push(pair);
        }
        bonds.sort_unstable();
    }
    Ok((Imported { particles, bonds }, lines))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPHERE: &str = "LAMMPS data file\n\n3 atoms\n2 atom types\n1 bonds\n\n-1 1 xlo xhi\n\nAtoms # sphere\n\n\
                          1 1 0.002 2600 0 0 0\n7 2 0.002 2600 0.002 0 0 0 0 0\n3 1 0.004 2600 0 0.003 0\n\n\
                          Velocities\n\n7 0.5 0 0 0 0 2\n\nBonds\n\n1 1 7 1\n";

    #[test]
    fn sphere_atoms_velocities_and_bonds_are_read() {
        let material = |t: u32| if t == 2 { "sand".to_string() } else { "glass".to_string() };
        let (read, lines) = read_data(SPHERE, "s.data", &material).unwrap();
        let ids: Vec<u32> = read.particles.iter().map(|p| p.id.0).collect();
        assert_eq!(ids, [1, 7, 3]);
        let p = &read.particles[1];
        assert_eq!((p.position, p.radius, p.material.as_str()), (Vector::new(0.002, 0.0, 0.0), 0.001, "sand"));
        assert_eq!((p.velocity, p.spin), (Vector::new(0.5, 0.0, 0.0), Vector::new(0.0, 0.0, 2.0)));
        assert_eq!(lines, [(11, 2600.0), (12, 2600.0), (13, 2600.0)]);
        assert_eq!(read.bonds, [[ParticleId(1), ParticleId(7)]]);
    }

    #[test]
    fn bpm_sphere_puts_the_molecule_before_the_type() {
        let text = "title\n1 atoms\nAtoms # bpm/sphere\n\n4 9 2 0.001 1000 1 2 3\n";
        let (read, lines) = read_data(text, "b.data", &|t| format!("type{t}")).unwrap();
        let p = &read.particles[0];
        assert_eq!((p.id, p.material.as_str(), p.position), (ParticleId(4), "type2", Vector::new(1.0, 2.0, 3.0)));
        assert_eq!(lines, [(5, 1000.0)]);
    }

    #[test]
    fn bad_files_are_refused_naming_line_column_and_value() {
        let refusal = |text: &str| read_data(text, "f.data", &|_| "glass".to_string()).unwrap_err();
        assert_eq!(refusal("title\n"), "f.data: no Atoms section");
        assert_eq!(
            refusal("title\nAtoms # atomic\n1 1 0 0 0\n"),
            "f.data:2: `Atoms # atomic`: the style comment must name `sphere` or `bpm/sphere`, whose columns are read"
        );
        assert_eq!(
            refusal("title\n2 atoms\nAtoms # sphere\n1 1 0.002 2600 0 0 0\n"),
            "f.data:3: the Atoms section holds 1 lines, where the header gives 2 atoms"
        );
        assert_eq!(
            refusal("title\nAtoms # sphere\n1 1 0.002 2600 0 x 0\n"),
            "f.data:3: column 6 (`y`): `x` is not a number"
        );
        assert_eq!(
            refusal("title\nAtoms # sphere\n1 1 0.002 2600 0 0 0 0 1 0\n"),
            "f.data:3: image flag 2: `1`: the run has no periodic box (accepted: 0)"
        );
        assert_eq!(
            refusal("title\nAtoms # sphere\n1 1 0.002 2600 0 0 0\n1 1 0.002 2600 1 0 0\n"),
            "f.data:4: atom 1 is given twice (first at line 3)"
        );
        assert_eq!(
            refusal("title\nAtoms # sphere\n1 1 0.002 2600 0 0 0\nBonds\n1 1 1 2\n"),
            "f.data:5: column 4 (`atom-2`): `2` is not an atom of the Atoms section"
        );
        assert_eq!(
            refusal("title\nAtoms # sphere\n1 1 0.002 2600 0 0 0\nBonds\n1 1 1 1\n"),
            "f.data:5: the bond 1-1 bonds an atom to itself"
        );
        let twice = "title\nAtoms # sphere\n1 1 0.002 2600 0 0 0\n2 1 0.002 2600 1 0 0\nBonds\n1 1 1 2\n2 1 2 1\n";
        assert_eq!(refusal(twice), "f.data:7: the bond 2-1 is given twice (first at line 6)");
    }
}
