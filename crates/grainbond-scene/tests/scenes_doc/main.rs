//! Keeps docs/scenes.md, the reference of the scene file, true to the code.
//!
//! - Every struct and enum a scene file can hold (found by tracing serde's deserialization of a
//!   `Scene`, see `trace.rs` beside this file: a type, field or variant added anywhere in the scene's
//!   tree is found without being listed here) has a section headed "### `Type`" that names
//!   each of its fields, its variants and the fields of its struct variants in backticks; the
//!   failure lists every identifier missing.
//! - Every ```ron block parses: as a whole `Scene`, read and checked as a scene file is, outside
//!   a type's section; as the section's type inside one. Every example of a reference table
//!   parses too: a variant as the enum, a field put into its struct's RON block.

mod page;
mod trace;

use grainbond_bond::{
    BondMaterial, BondReference, Creep, CreepRate, Criterion, Damage, FractureEnergy, Softening, SofteningBranch,
    StrengthDistribution, ThresholdSpec, Thresholds,
};
use grainbond_contact::{ContactMaterial, NormalDamping, NormalLaw, StiffnessReading};
use grainbond_geom::{Cone, ContactPoint, Cylinder, Plane, Side, Wall};
use grainbond_scene::{
    AssignStage, BondListFile, BondPairs, BondStage, CompressEnd, CompressStage, CsvSource, Damping, Diameters,
    HoldStage, Imported, ImportedParticle, LammpsDataSource, LatticeSpec, LoadEnd, LoadMethod, LoadStage,
    MassScalingSpec, Material, MotionSpec, NeighborSettings, OutputSettings, ParticleSource, ParticleSpec, Parting,
    PlaceWallStage, Probe, QuasiStaticSpec, RandomAxisymmetricSpec, RandomBoxSpec, RandomCylinderSpec, Record, Region,
    RemoveStage, RunStage, Scene, Selection, ServoSpec, ServoTarget, SettleStage, Stage, StressMeasure, TimeStep,
    VtkFormat, WallArea, WallMotion, WallMotionStage, WallSpec,
};
use page::{names, ron_blocks, rows, sections, with_field};
use std::path::Path;
use trace::{Registry, Shape};

/// The text of docs/scenes.md.
fn page() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenes.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The format of a scene file.
fn scene_format() -> Registry {
    trace::trace::<Scene>().unwrap_or_else(|e| panic!("tracing the scene types: {e}"))
}

/// What `page` leaves out of `format`: `Type` for a type without a section, `Type.name` for a
/// field, variant or field of a struct variant its section does not name; and `Type?` for a
/// section whose type the format does not hold (renamed or gone).
fn missing(page: &str, format: &Registry) -> Vec<String> {
    let sections = sections(page);
    let mut out = Vec::new();
    for (name, shape) in format {
        let Some(section) = sections.iter().find(|s| s.type_name == Some(name)) else {
            out.push(name.to_string());
            continue;
        };
        let identifiers: Vec<&str> = match shape {
            Shape::Struct(fields) => fields.clone(),
            Shape::Enum(variants) => {
                variants.iter().flat_map(|(v, fields)| std::iter::once(*v).chain(fields.iter().copied())).collect()
            }
        };
        let absent = identifiers.into_iter().filter(|i| !names(&section.text, i));
        out.extend(absent.map(|i| format!("{name}.{i}")));
    }
    let unknown = sections.iter().filter_map(|s| s.type_name).filter(|t| !format.contains_key(t));
    out.extend(unknown.map(|t| format!("{t}?")));
    out
}

/// Parses `text` as the type called `name`: `None` for a name this test does not know.
fn parse_as(name: &str, text: &str) -> Option<Result<(), String>> {
    macro_rules! parsers {
        ($($t:ident),* $(,)?) => {
            match name {
                $(stringify!($t) => Some(ron::from_str::<$t>(text).map(|_| ()).map_err(|e| e.to_string())),)*
                _ => None,
            }
        };
    }
    parsers! {
        Scene, Material, ContactMaterial, StiffnessReading, NormalDamping, NormalLaw, BondMaterial, BondReference,
        ContactPoint, Criterion, ThresholdSpec, Thresholds, StrengthDistribution, Damage, Softening, FractureEnergy,
        SofteningBranch, Creep, CreepRate, ParticleSource, ParticleSpec, MotionSpec, LatticeSpec, Diameters,
        RandomBoxSpec, RandomCylinderSpec, RandomAxisymmetricSpec, WallSpec, Wall, Plane, Cylinder, Cone, Side,
        TimeStep, NeighborSettings, Region, Record, Probe, OutputSettings, Stage, RunStage, SettleStage, BondStage,
        AssignStage, Selection, RemoveStage, LoadStage, LoadEnd, HoldStage, CsvSource, LammpsDataSource, Imported,
        ImportedParticle, WallArea, VtkFormat, BondPairs, BondListFile, WallMotionStage, WallMotion, ServoSpec,
        ServoTarget, PlaceWallStage, CompressStage, StressMeasure, CompressEnd, Damping, LoadMethod, QuasiStaticSpec,
        MassScalingSpec, Parting,
    }
}

/// Why `text`, an example (`what`) of the section of type `name`, does not parse; `None` where
/// it does. A whole scene is read and checked as a scene file is.
fn refusal(name: &str, what: &str, text: &str) -> Option<String> {
    let parsed = match name {
        "Scene" => Some(Scene::from_ron(text, "docs/scenes.md").map(|_| ()).map_err(|e| e.to_string())),
        _ => parse_as(name, text),
    };
    match parsed {
        None => Some(format!("`{name}`: no parser for it in parse_as (tests/scenes_doc/main.rs)")),
        Some(Err(e)) => Some(format!("`{name}`, {what} `{text}`: {e}")),
        Some(Ok(())) => None,
    }
}

/// Why the table example `row` of the section of type `name`, of the shape `shape`, whose
/// first RON block is `block`, does not parse; `None` where it does. A struct's field is tried
/// in place in the block, a variant as the enum.
fn row_refusal(name: &str, shape: Option<&Shape>, block: Option<&String>, row: &page::Row) -> Option<String> {
    let Some(Shape::Struct(_)) = shape else {
        return refusal(name, "the example", row.example);
    };
    let Some(block) = block else {
        return Some(format!("`{name}`: no ```ron block to try the example of `{}` in", row.key));
    };
    match with_field(block, row.example) {
        Some(text) if row.example.starts_with(&format!("{}:", row.key)) => parse_as(name, &text)
            .unwrap_or(Ok(()))
            .err()
            .map(|e| format!("`{name}`, the example `{}` of `{}`: {e}", row.example, row.key)),
        _ => Some(format!("`{name}`: the example of `{}` is not `{0}: value`", row.key)),
    }
}

/// Every example of `page` that does not parse, with why.
fn broken_examples(page: &str, format: &Registry) -> Vec<String> {
    let mut out = Vec::new();
    for section in sections(page) {
        let blocks = ron_blocks(&section.text);
        let Some(name) = section.type_name else {
            let refused = blocks.iter().filter_map(|block| Scene::from_ron(block, "docs/scenes.md").err());
            out.extend(refused.map(|e| format!("the scene under \"{}\": {e}", section.heading)));
            continue;
        };
        out.extend(blocks.iter().filter_map(|block| refusal(name, "block", block)));
        let shape = format.get(name);
        out.extend(rows(&section.text).iter().filter_map(|row| row_refusal(name, shape, blocks.first(), row)));
    }
    out
}

/// The types a scene file holds today, an independent list (by name, space-separated): the
/// tracer must reach them all.
const KNOWN_TYPES: &str = "Scene Material ContactMaterial StiffnessReading NormalDamping NormalLaw BondMaterial \
    BondReference ContactPoint Criterion ThresholdSpec Thresholds StrengthDistribution Damage Softening \
    FractureEnergy SofteningBranch Creep CreepRate ParticleSource ParticleSpec MotionSpec LatticeSpec \
    Diameters RandomBoxSpec RandomCylinderSpec RandomAxisymmetricSpec WallSpec Wall Plane Cylinder Cone \
    Side TimeStep NeighborSettings Region Record Probe OutputSettings Stage RunStage SettleStage \
    BondStage AssignStage Selection RemoveStage LoadStage LoadEnd HoldStage BondPairs BondListFile CsvSource \
    LammpsDataSource Imported ImportedParticle VtkFormat WallMotionStage WallMotion ServoSpec ServoTarget WallArea \
    PlaceWallStage CompressStage StressMeasure CompressEnd Damping";

#[test]
fn the_tracer_reaches_every_type_and_name_of_a_scene() {
    let format = scene_format();
    let names: Vec<&str> = format.keys().copied().collect();
    eprintln!("the scene format holds {} types: {}", names.len(), names.join(", "));
    for known in KNOWN_TYPES.split_whitespace() {
        assert!(format.contains_key(known), "the tracer did not reach `{known}` (it found {names:?})");
    }
    // Names read off the sources: a struct's fields, a struct variant's, a nested enum's variants.
    let Some(Shape::Struct(fields)) = format.get("SettleStage") else { panic!("SettleStage is a struct") };
    assert_eq!(fields, &["kinetic_energy_per_particle", "min_time", "max_time"]);
    let Some(Shape::Enum(variants)) = format.get("LoadEnd") else { panic!("LoadEnd is an enum") };
    let failure = variants.iter().find(|(v, _)| *v == "Failure").map(|(_, f)| f.clone());
    assert_eq!(
        failure,
        Some(vec!["drop_fraction", "confirm_displacement", "confirm_time", "max_displacement", "parting"])
    );
    let fields_of = |name: &str, variant: &str| match format.get(name) {
        Some(Shape::Enum(variants)) => variants.iter().find(|(v, _)| *v == variant).map(|(_, f)| f.clone()),
        _ => None,
    };
    assert_eq!(fields_of("Selection", "TouchingWall"), Some(vec!["wall", "tolerance"]));
    assert_eq!(fields_of("StrengthDistribution", "Normal"), Some(vec!["mean", "std_dev", "floor"]));
    assert_eq!(fields_of("Region", "Ball"), Some(vec!["center", "radius"]));
    let Some(Shape::Enum(rates)) = format.get("CreepRate") else { panic!("CreepRate is an enum") };
    assert_eq!(rates.iter().map(|(v, _)| *v).collect::<Vec<_>>(), ["Power", "Exponential"]);
    assert!(!format.contains_key("Source"), "a skipped field's type is no part of the file");
}

#[test]
fn every_field_and_variant_of_the_scene_types_is_documented() {
    let missing = missing(&page(), &scene_format());
    assert!(
        missing.is_empty(),
        "docs/scenes.md does not document {} identifiers of the scene format: {}\n(`Type`: no section headed \
         \"### `Type`\"; `Type.name`: its section does not name `name` in backticks; `Type?`: a section for a type \
         the format does not hold)",
        missing.len(),
        missing.join(", ")
    );
}

#[test]
fn the_documentation_check_finds_what_the_page_leaves_out() {
    let page = page().replace("`mu_o`", "`mu_x`").replace("### `Cone`", "### Cone").replace("`Time`", "`Tim`");
    let missing = missing(&page, &scene_format());
    for expected in ["ContactMaterial.mu_o", "Cone", "LoadEnd.Time"] {
        assert!(missing.iter().any(|m| m == expected), "{expected} not reported: {missing:?}");
    }
}

#[test]
fn every_ron_example_of_the_page_parses() {
    let page = page();
    let broken = broken_examples(&page, &scene_format());
    assert!(broken.is_empty(), "examples of docs/scenes.md that do not parse:\n{}", broken.join("\n"));
    let blocks: usize = sections(&page).iter().map(|s| ron_blocks(&s.text).len()).sum();
    let examples: usize = sections(&page).iter().map(|s| rows(&s.text).len()).sum();
    assert!(blocks >= 25 && examples >= 200, "only {blocks} RON blocks and {examples} table examples were read");
}

#[test]
fn the_example_check_finds_a_broken_example() {
    let page = page()
        .replace("`k_n: 5.1e7` |", "`k_n: \"stiff\"` |")
        .replace("`Restitution(0.3)` |", "`Restitution(0.3, 0.4)` |")
        .replace("time_step: Fixed(5e-6),", "time_step: Fixed(-1.0),");
    let broken = broken_examples(&page, &scene_format());
    for expected in ["`ContactMaterial`, the example `k_n: \"stiff\"`", "`NormalDamping`", "the scene under"] {
        assert!(broken.iter().any(|b| b.contains(expected)), "{expected} not reported: {broken:#?}");
    }
}
