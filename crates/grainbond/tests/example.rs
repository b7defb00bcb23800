//! Pins `grainbond example`: it lists the built-in tests, each of which it prints or writes as
//! a commented scene file that reads back as a scene and passes `grainbond check --quick`;
//! it refuses an unknown name (naming the known ones) and an existing --out file unless
//! --force.

use grainbond_scene::Scene;
use std::path::Path;
use std::process::{Command, Output};

const GRAINBOND: &str = env!("CARGO_BIN_EXE_grainbond");

fn grainbond(args: &[&str]) -> Output {
    Command::new(GRAINBOND).args(args).output().unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).unwrap()
}

/// The names `grainbond example` lists, one a line before its summary.
fn listed() -> Vec<String> {
    let list = grainbond(&["example"]);
    assert!(list.status.success());
    stdout(&list).lines().filter_map(|line| line.split_whitespace().next()).map(String::from).collect()
}

#[test]
fn the_built_in_tests_are_listed() {
    let names = listed();
    for name in ["hourglass", "single_bond", "bouncing_bead"] {
        assert!(names.iter().any(|n| n == name), "{name} not in {names:?}");
    }
}

#[test]
fn every_example_is_a_commented_scene_that_passes_a_quick_check() {
    let dir = tempfile::tempdir().unwrap();
    for name in listed() {
        let file = dir.path().join(format!("{name}.ron"));
        let written = grainbond(&["example", &name, "--out", file.to_str().unwrap()]);
        assert!(written.status.success(), "{name}: {}", String::from_utf8_lossy(&written.stderr));
        let text = std::fs::read_to_string(&file).unwrap();
        assert_eq!(stdout(&grainbond(&["example", &name])), text, "{name}: printed and written differ");
        let comments = text.lines().filter(|line| line.trim_start().starts_with("//")).count();
        assert!(comments >= 8, "{name}: {comments} comment lines");
        Scene::from_file(&file).unwrap_or_else(|e| panic!("{name}: {e}"));
        let check = grainbond(&["check", "--quick", "--quiet", file.to_str().unwrap()]);
        assert!(check.status.success(), "{name}: {}{}", stdout(&check), String::from_utf8_lossy(&check.stderr));
    }
}

#[test]
fn the_built_in_hourglass_is_its_example() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/hourglass.ron");
    assert_eq!(stdout(&grainbond(&["example", "hourglass"])), std::fs::read_to_string(data).unwrap());
}

#[test]
fn an_unknown_name_and_an_existing_file_are_refused() {
    let unknown = grainbond(&["example", "hourglas"]);
    let message = String::from_utf8_lossy(&unknown.stderr);
    assert!(!unknown.status.success());
    assert!(message.contains("`hourglas`") && message.contains("hourglass, single_bond"), "{message}");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("mine.ron");
    std::fs::write(&file, "my own scene").unwrap();
    let path = file.to_str().unwrap();
    let refused = grainbond(&["example", "single_bond", "--out", path]);
    assert!(!refused.status.success() && String::from_utf8_lossy(&refused.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "my own scene", "the file is left alone");
    assert!(grainbond(&["example", "single_bond", "--out", path, "--force"]).status.success());
    assert!(std::fs::read_to_string(&file).unwrap().contains("single bond"));
}

#[test]
fn help_tells_of_scene_files_and_examples() {
    let help = stdout(&grainbond(&["--help"]));
    assert!(help.contains("docs/scenes.md") && help.contains("grainbond example"), "{help}");
    let help = stdout(&grainbond(&["example", "--help"]));
    assert!(help.contains("--out") && help.contains("--force"), "{help}");
}
