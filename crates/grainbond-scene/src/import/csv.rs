//! The CSV tables of packings (`id,x,y,z,radius[,material][,group][,motion]`) and bond lists
//! (`i,j`): reading them, each refusal naming the file, the line, the column and the value, and
//! writing them in the format they are read in (numbers in Rust's shortest form that reads back
//! to the same bits).

use super::{Imported, ImportedParticle};
use crate::scene::MotionSpec;
use grainbond_geom::ParticleId;
use grainbond_geom::math::{Real, Vector};
use std::collections::HashSet;
use std::fmt::Write as _;

/// The columns of a packing table, in the order `grainbond export --csv` writes them; the
/// first five are required.
pub const PACKING_COLUMNS: [&str; 8] = ["id", "x", "y", "z", "radius", "material", "group", "motion"];

/// The lines of `text` that are not blank, without their comments (`#` to the end of the
/// line), each with its number (1-based), its fields split at commas and trimmed.
fn rows(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines().enumerate().filter_map(|(k, line)| {
        let line = line.split('#').next().unwrap_or("").trim();
        (!line.is_empty()).then(|| (k + 1, line.split(',').map(str::trim).collect()))
    })
}

/// Where each column of `header` lies, for `names` (`None`: absent); refused where a column is
/// unknown or given twice, or one of the `required` first names is missing.
fn columns(header: &[&str], names: &[&str], required: usize, at: &str) -> Result<Vec<Option<usize>>, String> {
    let mut place = vec![None; names.len()];
    for (c, column) in header.iter().enumerate() {
        let Some(k) = names.iter().position(|n| n == column) else {
            return Err(format!(
                "{at}: column {} of the header: unknown column `{column}` (accepted: {})",
                c + 1,
                names.join(", ")
            ));
        };
        if place[k].replace(c).is_some() {
            return Err(format!("{at}: column {} of the header: `{column}` is given twice", c + 1));
        }
    }
    if let Some(k) = (0..required).find(|&k| place[k].is_none()) {
        return Err(format!(
            "{at}: the header has no column `{}` (required: {})",
            names[k],
            names[..required].join(", ")
        ));
    }
    Ok(place)
}

/// One row's fields, read against the header's columns.
struct Row<'a> {
    fields: Vec<&'a str>,
    header: &'a [&'a str],
    /// Its line (1-based).
    line: usize,
    /// `file:line`.
    at: String,
}

impl Row<'_> {
    /// The field in column `c`, `""` where the row is short (refused before it is read).
    fn field(&self, c: usize) -> &str {
        self.fields.get(c).copied().unwrap_or("")
    }

    /// The refusal of column `c`'s value for `reason`.
    fn bad(&self, c: usize, reason: &str) -> String {
        format!("{}: column {} (`{}`): `{}` {reason}", self.at, c + 1, self.header[c], self.field(c))
    }

    fn id(&self, c: usize) -> Result<ParticleId, String> {
        self.field(c)
            .parse()
            .map(ParticleId)
            .map_err(|_| self.bad(c, &format!("is not a particle id (accepted: an integer from 0 to {})", u32::MAX)))
    }

    fn number(&self, c: usize) -> Result<Real, String> {
        let value: Real = self.field(c).parse().map_err(|_| self.bad(c, "is not a number"))?;
        match value.is_finite() {
            true => Ok(value),
            false => Err(self.bad(c, "is not finite")),
        }
    }
}

/// The rows after the header, each checked to have the header's number of fields.
fn body<'a>(text: &'a str, file: &str, header: &'a [&'a str], rows_after: usize) -> Result<Vec<Row<'a>>, String> {
    rows(text)
        .skip(rows_after)
        .map(|(line, fields)| {
            let at = format!("{file}:{line}");
            match fields.len() == header.len() {
                true => Ok(Row { fields, header, line, at }),
                false => Err(format!("{at}: {} fields, where the header names {}", fields.len(), header.len())),
            }
        })
        .collect()
}

/// Reads a packing table (`file` names it in errors); the particles without a material take
/// `material`. Also gives the line of each particle.
pub(super) fn read_packing(text: &str, file: &str, material: &str) -> Result<(Imported, Vec<usize>), String> {
    let Some((_, header)) = rows(text).next() else {
        return Err(format!("{file}: no header (required: a line naming the columns, e.g. `id,x,y,z,radius`)"));
    };
    let place = columns(&header, &PACKING_COLUMNS, 5, &format!("{file}:header"))?;
    let required = |k: usize| place[k].unwrap_or(0);
    let mut seen = HashSet::new();
    let (mut particles, mut lines) = (Vec::new(), Vec::new());
    for row in body(text, file, &header, 1)? {
        let id = row.id(required(0))?;
        if !seen.insert(id) {
            return Err(format!("{}: id {id} is given twice in the file", row.at));
        }
        let text_of = |k: usize| place[k].map_or("", |c| row.field(c));
        let position = Vector::new(row.number(required(1))?, row.number(required(2))?, row.number(required(3))?);
        let motion = match text_of(7) {
            "" | "free" => MotionSpec::Free,
            "fixed" => MotionSpec::Fixed,
            _ => return Err(row.bad(place[7].unwrap_or(0), "is not a motion (accepted: free, fixed, or empty)")),
        };
        particles.push(ImportedParticle {
            id,
            position,
            radius: row.number(required(4))?,
            material: match text_of(5) {
                "" => material.to_string(),
                name => name.to_string(),
            },
            group: Some(text_of(6)).filter(|g| !g.is_empty()).map(str::to_string),
            motion,
            velocity: Vector::zeros(),
            spin: Vector::zeros(),
        });
        lines.push(row.line);
    }
    Ok((Imported { particles, bonds: Vec::new() }, lines))
}

/// Reads a bond list (`i,j`); refused where a pair is a self-pair or given twice (in either
/// order) or names an id `known` does not know. The pairs come the smaller id first, sorted.
pub(super) fn read_bond_list(
    text: &str,
    file: &str,
    known: &dyn Fn(ParticleId) -> bool,
) -> Result<Vec<[ParticleId; 2]>, String> {
    let Some((_, header)) = rows(text).next() else {
        return Err(format!("{file}: no header (required: the line `i,j`)"));
    };
    let place = columns(&header, &["i", "j"], 2, &format!("{file}:header"))?;
    let (ci, cj) = (place[0].unwrap_or(0), place[1].unwrap_or(1));
    let mut pairs = Vec::new();
    let mut seen = std::collections::HashMap::new();
    for row in body(text, file, &header, 1)? {
        let (i, j) = (row.id(ci)?, row.id(cj)?);
        for (c, id) in [(ci, i), (cj, j)] {
            if !known(id) {
                return Err(row.bad(c, "is not the id of a particle of the scene"));
            }
        }
        if i == j {
            return Err(format!("{}: the pair {i},{j} bonds a particle to itself", row.at));
        }
        let pair = [i.min(j), i.max(j)];
        if let Some(first) = seen.insert(pair, row.at.clone()) {
            return Err(format!("{}: the pair {i},{j} is given twice (first at {first})", row.at));
        }
        pairs.push(pair);
    }
    pairs.sort_unstable();
    Ok(pairs)
}

/// A name fit for a CSV field: no comma, `#` or line break, no space at either end.
fn plain(name: &str, what: &str) -> Result<(), String> {
    match name.contains([',', '#', '\n', '\r']) || name.trim() != name {
        true => Err(format!(
            "the {what} name `{name}` cannot be written in CSV (it holds a comma, `#`, a line \
                             break or spaces at an end)"
        )),
        false => Ok(()),
    }
}

/// The packing table of `particles`, in the format [`Csv`](crate::ParticleSource::Csv) reads:
/// every column, numbers in their shortest form that reads back to the same bits. Velocities
/// and spins are not written (the table holds particles at rest); a driven particle is refused.
pub fn packing_csv(particles: &[ImportedParticle]) -> Result<String, String> {
    let mut out = PACKING_COLUMNS.join(",");
    out.push('\n');
    for p in particles {
        let motion = match p.motion {
            MotionSpec::Free => "free",
            MotionSpec::Fixed => "fixed",
            MotionSpec::Driven(_) => {
                return Err(format!("particle {} is driven: the table's motion is free or fixed", p.id));
            }
        };
        plain(&p.material, "material")?;
        let group = p.group.as_deref().unwrap_or("");
        plain(group, "group")?;
        let x = p.position;
        // Writing into a String cannot fail.
        let _ = writeln!(out, "{},{:?},{:?},{:?},{:?},{},{group},{motion}", p.id, x.x, x.y, x.z, p.radius, p.material);
    }
    Ok(out)
}

/// The bond list of `pairs`, in the format [`BondPairs::Csv`](crate::BondPairs::Csv) reads.
pub fn bond_list_csv(pairs: &[[ParticleId; 2]]) -> String {
    let mut out = String::from("i,j\n");
    for [i, j] in pairs {
        let _ = writeln!(out, "{i},{j}");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_packing_reads_back_to_the_bit_what_was_written() {
        let particles = vec![
            ImportedParticle {
                id: ParticleId(40),
                position: Vector::new(0.1 + 0.2, -1e-300, 5e-324),
                radius: 1.0 / 3.0 * 1e-3,
                material: "glass".into(),
                group: Some("grip".into()),
                motion: MotionSpec::Fixed,
                velocity: Vector::zeros(),
                spin: Vector::zeros(),
            },
            ImportedParticle {
                id: ParticleId(3),
                position: Vector::new(std::f64::consts::PI, 2.0, -0.0),
                radius: 0.002,
                material: "sand".into(),
                group: None,
                motion: MotionSpec::Free,
                velocity: Vector::zeros(),
                spin: Vector::zeros(),
            },
        ];
        let text = packing_csv(&particles).unwrap();
        let (read, lines) = read_packing(&text, "p.csv", "glass").unwrap();
        assert_eq!(lines, [2, 3]);
        assert_eq!(read.particles, particles);
        for (a, b) in read.particles.iter().zip(&particles) {
            assert_eq!(a.position.map(f64::to_bits), b.position.map(f64::to_bits));
        }
    }

    #[test]
    fn columns_come_in_any_order_with_comments_and_defaults() {
        let text = "# made by hand\nradius, z,y,x,id ,motion\n\n0.001,3,2,1,9, # no motion given\n";
        let (read, _) = read_packing(text, "p.csv", "glass").unwrap();
        let p = &read.particles[0];
        assert_eq!((p.id, p.position, p.radius), (ParticleId(9), Vector::new(1.0, 2.0, 3.0), 0.001));
        assert_eq!((p.material.as_str(), &p.group, p.motion), ("glass", &None, MotionSpec::Free));
    }

    #[test]
    fn bad_rows_are_refused_naming_file_line_column_and_value() {
        let refusal = |text: &str| read_packing(text, "p.csv", "glass").unwrap_err();
        let head = "id,x,y,z,radius\n";
        assert_eq!(refusal(""), "p.csv: no header (required: a line naming the columns, e.g. `id,x,y,z,radius`)");
        assert_eq!(
            refusal("id,x,y,z\n"),
            "p.csv:header: the header has no column `radius` (required: id, x, y, z, radius)"
        );
        assert_eq!(
            refusal("id,x,y,z,radius,colour\n"),
            "p.csv:header: column 6 of the header: unknown column `colour` (accepted: id, x, y, z, radius, material, \
             group, motion)"
        );
        assert_eq!(refusal(&format!("{head}1,0,0,0\n")), "p.csv:2: 4 fields, where the header names 5");
        assert_eq!(refusal(&format!("{head}1,0,abc,0,1\n")), "p.csv:2: column 3 (`y`): `abc` is not a number");
        assert_eq!(refusal(&format!("{head}1,0,0,NaN,1\n")), "p.csv:2: column 4 (`z`): `NaN` is not finite");
        assert_eq!(
            refusal(&format!("{head}-1,0,0,0,1\n")),
            "p.csv:2: column 1 (`id`): `-1` is not a particle id (accepted: an integer from 0 to 4294967295)"
        );
        assert_eq!(refusal(&format!("{head}1,0,0,0,1\n\n1,1,0,0,1\n")), "p.csv:4: id 1 is given twice in the file");
        assert_eq!(
            refusal("id,x,y,z,radius,motion\n1,0,0,0,1,driven\n"),
            "p.csv:2: column 6 (`motion`): `driven` is not a motion (accepted: free, fixed, or empty)"
        );
    }

    #[test]
    fn a_bond_list_refuses_self_pairs_and_repeats() {
        assert_eq!(
            read_bond_list("i,j\n5,2\n1,9\n", "b.csv", &|_| true).unwrap(),
            [[ParticleId(1), ParticleId(9)], [ParticleId(2), ParticleId(5)]]
        );
        assert_eq!(
            read_bond_list("i,j\n3,3\n", "b.csv", &|_| true).unwrap_err(),
            "b.csv:2: the pair 3,3 bonds a particle to itself"
        );
        assert_eq!(
            read_bond_list("i,j\n1,2\n2,1\n", "b.csv", &|_| true).unwrap_err(),
            "b.csv:3: the pair 2,1 is given twice (first at b.csv:2)"
        );
        assert_eq!(
            read_bond_list("i,j\n1,8\n", "b.csv", &|id| id.0 < 5).unwrap_err(),
            "b.csv:2: column 2 (`j`): `8` is not the id of a particle of the scene"
        );
        let pairs = [[ParticleId(0), ParticleId(7)]];
        assert_eq!(read_bond_list(&bond_list_csv(&pairs), "b.csv", &|_| true).unwrap(), pairs);
    }
}
