//! `grainbond example`: the commented starting scene of each built-in test, printed or written
//! to a file, to copy and change into a new test (docs/scenes.md is the reference of the format).

use clap::Args;
use std::path::PathBuf;

/// A built-in example scene.
pub(crate) struct Example {
    /// The name `grainbond example` takes.
    pub(crate) name: &'static str,
    /// What it is, in a line.
    pub(crate) summary: &'static str,
    /// The scene file, with its comments.
    pub(crate) text: &'static str,
}

/// The hourglass traction test, the scene `grainbond run` runs without one.
pub(crate) const HOURGLASS: &str = include_str!("../../../data/scenes/hourglass.ron");

/// The examples, in the order they are listed. Adding one is adding its scene file under
/// data/scenes/ and a row here; the tests check that every row parses and passes `check --quick`.
pub(crate) const EXAMPLES: &[Example] = &[
    Example {
        name: "hourglass",
        summary: "the hourglass traction test (the built-in scene of `grainbond run`): pour, settle, bond, grip, \
                  pull until the sample fails",
        text: HOURGLASS,
    },
    Example {
        name: "single_bond",
        summary: "two beads joined by one bond, pulled apart: the force at break is the bond strength",
        text: include_str!("../../../data/scenes/single_bond.ron"),
    },
    Example {
        name: "bouncing_bead",
        summary: "a bead dropped onto a floor: contact and restitution, no bond",
        text: include_str!("../../../data/scenes/bouncing_bead.ron"),
    },
    Example {
        name: "hourglass_softening",
        summary: "the hourglass with softening bonds that dissipate a fracture energy before they break",
        text: include_str!("../../../data/scenes/hourglass_softening.ron"),
    },
    Example {
        name: "hourglass_creep",
        summary: "the hourglass as a creep test: ageing bonds, the pulling force held by a servo until failure",
        text: include_str!("../../../data/scenes/hourglass_creep.ron"),
    },
    Example {
        name: "hourglass_quasi_static",
        summary: "the hourglass pulled quasi-statically: increments of equilibrium, bonds broken one at a time \
                  (the limit of a vanishing pull rate)",
        text: include_str!("../../../data/scenes/hourglass_quasi_static.ron"),
    },
    Example {
        name: "ucs",
        summary: "unconfined compression of a bonded cylinder between platens: peak stress, Young's modulus, \
                  Poisson's ratio",
        text: include_str!("../../../data/scenes/ucs.ron"),
    },
    Example {
        name: "brazilian",
        summary: "diametral (Brazilian) compression of a bonded disc between platens: the tensile strength \
                  2P/(pi D t)",
        text: include_str!("../../../data/scenes/brazilian.ron"),
    },
    Example {
        name: "triaxial",
        summary: "triaxial compression of a bonded cuboid in six walls, the sides servo-held at a confining \
                  pressure: the peak deviator stress",
        text: include_str!("../../../data/scenes/triaxial.ron"),
    },
];

/// The arguments of `grainbond example`.
#[derive(Args)]
pub(crate) struct ExampleArgs {
    /// The example's name; without it, the examples are listed.
    name: Option<String>,
    /// Write the scene to this file (default: print it).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Overwrite the --out file if it exists.
    #[arg(long)]
    force: bool,
}

/// Lists the examples, prints one, or writes it to `--out`.
pub(crate) fn example(args: &ExampleArgs, say: impl Fn(std::fmt::Arguments)) -> Result<(), String> {
    let Some(name) = &args.name else {
        let width = EXAMPLES.iter().map(|e| e.name.len()).max().unwrap_or(0);
        for e in EXAMPLES {
            say(format_args!("{:width$}  {}\n", e.name, e.summary));
        }
        return Ok(());
    };
    let Some(example) = EXAMPLES.iter().find(|e| e.name == name) else {
        let known: Vec<&str> = EXAMPLES.iter().map(|e| e.name).collect();
        return Err(format!("no example `{name}` (known: {})", known.join(", ")));
    };
    let Some(path) = &args.out else {
        say(format_args!("{}", example.text));
        return Ok(());
    };
    if path.exists() && !args.force {
        return Err(format!("{}: exists; choose another --out, or pass --force to overwrite it", path.display()));
    }
    std::fs::write(path, example.text).map_err(|e| format!("{}: cannot write the scene: {e}", path.display()))?;
    eprintln!("wrote the example `{name}` into {}: `grainbond check {0}` judges it", path.display());
    Ok(())
}
