//! Replays every checked-in fuzz input through its harness function on stable Rust: the seed
//! and minimised corpus (`fuzz/corpus/TARGET/`) and the inputs of fixed crashes
//! (`fuzz/regressions/TARGET/`). `cargo test --workspace` runs it, so a fixed crash stays
//! fixed without nightly or cargo-fuzz.

use std::path::{Path, PathBuf};

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz")
}

/// The files of `dir`, sorted; none when it does not exist.
fn files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

/// Runs `target` on every file of `dir`, naming the file that panics.
fn replay(target: &str, run: fn(&[u8]), dir: &Path) -> usize {
    let files = files(dir);
    for file in &files {
        let data = std::fs::read(file).unwrap();
        let outcome = std::panic::catch_unwind(|| run(&data));
        assert!(outcome.is_ok(), "{target}: {} panics", file.display());
    }
    files.len()
}

#[test]
fn every_target_has_a_corpus_and_every_input_passes() {
    for (target, run) in hymas_fuzz_harness::TARGETS {
        let corpus = fuzz_dir().join("corpus").join(target);
        let n = replay(target, *run, &corpus);
        assert!(n > 0, "{}: missing or empty", corpus.display());
        replay(target, *run, &fuzz_dir().join("regressions").join(target));
    }
}

#[test]
fn every_target_has_a_fuzz_target_and_no_folder_is_left_over() {
    let names: Vec<&str> = hymas_fuzz_harness::TARGETS.iter().map(|t| t.0).collect();
    for target in &names {
        let source = fuzz_dir().join("fuzz_targets").join(format!("{target}.rs"));
        assert!(source.is_file(), "{} is missing", source.display());
    }
    for folder in ["corpus", "regressions"] {
        let Ok(entries) = std::fs::read_dir(fuzz_dir().join(folder)) else {
            continue;
        };
        for entry in entries {
            let name = entry.unwrap().file_name().into_string().unwrap();
            assert!(
                names.contains(&name.as_str()),
                "fuzz/{folder}/{name}: no such target"
            );
        }
    }
}
