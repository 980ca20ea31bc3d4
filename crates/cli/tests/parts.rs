//! A series split into parts and merged (`hymas match --part`, `hymas merge`): the merge
//! prints, draws and stores exactly what one machine does, and refuses parts that are not
//! all the parts of one run, naming the file.

use crate::support;

use std::path::{Path, PathBuf};

use sha2::Digest;

use support::{hymas, one_clear_error, succeeded, text};

fn folder(name: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("hymas-parts-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&path);
    std::fs::create_dir_all(&path).unwrap();
    path
}

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

const SERIES: [&str; 6] = ["match", "--series", "6", "--seed", "3", "--minutes"];

/// Plays part `i` of `k` of the test's series into `dir`; its path.
fn part(dir: &Path, i: u32, k: u32, extra: &[&str]) -> PathBuf {
    let path = dir.join(format!("p{i}.part.json"));
    let spec = format!("{i}/{k}");
    let mut args = SERIES.to_vec();
    args.extend(["0.1", "--part", &spec, "--out", arg(&path)]);
    args.extend(extra);
    succeeded(&args);
    path
}

/// Every row of every table of the database at `path`, in order.
fn rows(path: &Path) -> Vec<String> {
    let db = rusqlite::Connection::open(path).unwrap();
    let mut tables = db
        .prepare("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")
        .unwrap();
    let names: Vec<String> = tables
        .query_map([], |row| row.get(0))
        .unwrap()
        .map(Result::unwrap)
        .collect();
    let mut out = Vec::new();
    for name in names {
        let mut select = db.prepare(&format!("SELECT * FROM {name}")).unwrap();
        let columns = select.column_count();
        let mut found = select.query([]).unwrap();
        while let Some(row) = found.next().unwrap() {
            let cells: Vec<String> = (0..columns)
                .map(|c| format!("{:?}", row.get_ref(c).unwrap()))
                .collect();
            out.push(format!("{name}: {}", cells.join(" | ")));
        }
    }
    out
}

#[test]
fn merged_parts_print_draw_and_store_what_one_machine_does() {
    let dir = folder("merge");
    let one = |extra: &[&str]| {
        let mut args = SERIES.to_vec();
        args.push("0.1");
        args.extend(extra);
        succeeded(&args)
    };
    let merge = |extra: &[&str]| {
        let mut args = vec!["merge", arg(&dir)];
        args.extend(extra);
        succeeded(&args)
    };
    for i in 1..=3 {
        part(&dir, i, 3, &[]);
    }
    assert_eq!(merge(&["--json"]), one(&["--json"]));
    assert_eq!(merge(&[]), one(&[]));
    let (ours, theirs) = (dir.join("ours.db"), dir.join("theirs.db"));
    let (drawn, one_drawn) = (dir.join("merged.svg"), dir.join("one.svg"));
    merge(&["--db", arg(&ours), "--figure", arg(&drawn)]);
    one(&["--db", arg(&theirs), "--figure", arg(&one_drawn)]);
    assert_eq!(
        std::fs::read(&drawn).unwrap(),
        std::fs::read(&one_drawn).unwrap()
    );
    let stored = rows(&ours);
    assert!(stored.len() > 6, "{stored:?}");
    assert_eq!(stored, rows(&theirs));
    // Merged again into the same store: the matches are there already, nothing is added.
    merge(&["--db", arg(&ours)]);
    assert_eq!(rows(&ours), stored);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn merge_refuses_parts_missing_twice_edited_or_of_another_run_naming_them() {
    let dir = folder("refuse");
    let parts: Vec<PathBuf> = (1..=3).map(|i| part(&dir, i, 3, &[])).collect();
    let merged = |paths: &[&Path]| {
        let mut args = vec!["merge"];
        args.extend(paths.iter().map(|p| arg(p)));
        one_clear_error(&hymas(&args))
    };
    let error = merged(&[&parts[0], &parts[2]]);
    assert!(error.contains("part 2 of 3 is missing"), "{error}");
    let error = merged(&[&parts[0], &parts[1], &parts[2], &parts[1]]);
    assert!(error.contains("part 2 of 3 is given twice"), "{error}");

    // A goal added by hand.
    let edited = dir.join("edited.part.json");
    let text = std::fs::read_to_string(&parts[1]).unwrap();
    let (header, body) = text.split_once('\n').unwrap();
    let mut value: serde_json::Value = serde_json::from_str(body).unwrap();
    let goals = value["reports"][0]["blue"]["goals"].as_u64().unwrap();
    value["reports"][0]["blue"]["goals"] = (goals + 1).into();
    std::fs::write(&edited, format!("{header}\n{value}\n")).unwrap();
    let error = merged(&[&parts[0], &edited, &parts[2]]);
    assert!(
        error.contains("edited.part.json was changed after it was written"),
        "{error}"
    );

    // Part 2 as another build wrote it, its checksum made right.
    let rebuilt = dir.join("rebuilt.part.json");
    let mut value: serde_json::Value = serde_json::from_str(body).unwrap();
    value["head"]["build"] = "0123456789abcdef".into();
    let body = value.to_string();
    let sum = sha2::Sha256::digest(body.as_bytes());
    let header = serde_json::json!({ "hymas_part": 1, "checksum": format!("{sum:x}") });
    std::fs::write(&rebuilt, format!("{header}\n{body}\n")).unwrap();
    let error = merged(&[&parts[0], &rebuilt, &parts[2]]);
    assert!(
        error
            .contains("rebuilt.part.json was written by another build of hymas (0123456789abcdef)"),
        "{error}"
    );
    // Cut short.
    let cut = dir.join("cut.part.json");
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    let error = merged(&[&parts[0], &cut, &parts[2]]);
    assert!(
        error.contains("cut.part.json was changed after it was written"),
        "{error}"
    );

    // Part 2 of a series from another seed.
    let other = folder("refuse-other");
    let path = other.join("p2.part.json");
    let output = hymas(&[
        "match",
        "--series",
        "6",
        "--seed",
        "4",
        "--minutes",
        "0.1",
        "--part",
        "2/3",
        "--out",
        arg(&path),
    ]);
    assert!(output.status.success(), "{}", support::text(&output.stderr));
    let error = merged(&[&parts[0], &path, &parts[2]]);
    assert!(
        error.contains("p2.part.json is a part of another run than")
            && error.contains("a series of 6 from seed 4 against a series of 6 from seed 3"),
        "{error}"
    );
    let error = merged(&[&dir.join("nothing-here.json")]);
    assert!(error.contains("cannot read"), "{error}");
    std::fs::write(dir.join("x.json"), "{}").unwrap();
    let error = merged(&[&dir.join("x.json")]);
    assert!(error.contains("x.json is not a part file"), "{error}");
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&other).unwrap();
}

#[test]
fn a_part_is_refused_without_its_file_of_a_learning_series_or_beyond_the_series() {
    let dir = folder("flags");
    let out = dir.join("p.part.json");
    let cases: [(&[&str], &str); 6] = [
        (
            &["match", "--series", "4", "--part", "1/2"],
            "add --out FILE",
        ),
        (
            &["match", "--part", "1/2", "--out", arg(&out)],
            "add --series N",
        ),
        (
            &[
                "match",
                "--series",
                "4",
                "--learn",
                "--part",
                "1/2",
                "--out",
                arg(&out),
            ],
            "cannot split a learning series",
        ),
        (
            &[
                "match",
                "--series",
                "4",
                "--part",
                "1/5",
                "--out",
                arg(&out),
            ],
            "splits into at most 4 parts",
        ),
        (
            &[
                "match",
                "--series",
                "4",
                "--part",
                "3/2",
                "--out",
                arg(&out),
            ],
            "1 <= I <= K",
        ),
        (
            &[
                "match",
                "--series",
                "4",
                "--part",
                "1/2",
                "--out",
                arg(&out),
                "--db",
                "x.db",
            ],
            "--db goes to `hymas merge`",
        ),
    ];
    for (args, says) in cases {
        let error = one_clear_error(&hymas(args));
        assert!(error.contains(says), "{args:?}: {error}");
    }
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_experiment_over_seeds_merges_to_what_one_machine_prints_stores_and_draws() {
    let dir = folder("seeds");
    let experiment = [
        "shoot",
        "reproduce",
        "--seeds",
        "2,5-6",
        "--collect-trials",
        "200",
        "--eval-trials",
        "40",
    ];
    let one = |extra: &[&str]| {
        let mut args = experiment.to_vec();
        args.extend(extra);
        succeeded(&args)
    };
    for i in 1..=2 {
        let out = dir.join(format!("p{i}.part.json"));
        let spec = format!("{i}/2");
        one(&["--part", &spec, "--out", arg(&out)]);
    }
    let merge = |extra: &[&str]| {
        let mut args = vec!["merge", arg(&dir)];
        args.extend(extra);
        succeeded(&args)
    };
    let (ours, theirs) = (dir.join("ours.db"), dir.join("theirs.db"));
    let (drawn, one_drawn) = (dir.join("ours"), dir.join("theirs"));
    let merged = merge(&["--json", "--db", arg(&ours), "--figures", arg(&drawn)]);
    let alone = one(&["--json", "--db", arg(&theirs), "--figures", arg(&one_drawn)]);
    assert_eq!(text(&merged), text(&alone));
    let report: serde_json::Value = serde_json::from_slice(&merged).unwrap();
    assert_eq!(report["seeds"].as_array().unwrap().len(), 3);
    assert_eq!(report["across"]["rbf-success"]["n"], 3);
    // The experiments' ids are those one machine gives: 6 a seed, in seed order.
    assert_eq!(report["seeds"][2]["policies"]["random"]["experiment"], 14);
    assert_eq!(rows(&ours), rows(&theirs));
    for seed in [2, 5, 6] {
        let name = format!("seed-{seed}/policies.svg");
        assert_eq!(
            std::fs::read(drawn.join(&name)).unwrap(),
            std::fs::read(one_drawn.join(&name)).unwrap()
        );
    }
    // The text tables too, into fresh stores.
    let text_merged = merge(&["--db", arg(&dir.join("a.db")), "--figures", arg(&drawn)]);
    let text_alone = one(&["--db", arg(&dir.join("b.db")), "--figures", arg(&drawn)]);
    assert_eq!(text(&text_merged), text(&text_alone));
    assert!(
        text(&text_alone).contains("| mean "),
        "{}",
        text(&text_alone)
    );
    let error = one_clear_error(&hymas(&[
        "shoot",
        "reproduce",
        "--part",
        "1/2",
        "--out",
        "x",
    ]));
    assert!(error.contains("add --seeds LIST"), "{error}");
    let error = one_clear_error(&hymas(&["shoot", "reproduce", "--seeds", "3,1-4"]));
    assert!(error.contains("seed 3 is given twice"), "{error}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_grid_of_settings_and_seeds_splits_by_cell_and_merges_to_one_machines_rows() {
    let dir = folder("grid");
    let grid = dir.join("grid.toml");
    std::fs::write(
        &grid,
        "matches = 3\nseeds = [1, 11]\nminutes = 0.2\n\n[settings]\n\
         \"team.switching_bonus\" = [0.0, 1.0]\n",
    )
    .unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["sweep", "run", "--grid", arg(&grid)];
        args.extend(extra);
        succeeded(&args)
    };
    let parts = dir.join("parts");
    std::fs::create_dir_all(&parts).unwrap();
    for i in 1..=3 {
        let out = parts.join(format!("p{i}.part.json"));
        let spec = format!("{i}/3");
        run(&["--part", &spec, "--out", arg(&out)]);
    }
    let merged = |extra: &[&str]| {
        let mut args = vec!["merge", arg(&parts)];
        args.extend(extra);
        succeeded(&args)
    };
    assert_eq!(merged(&["--json"]), run(&["--json"]));
    assert_eq!(merged(&[]), run(&[]));
    let report: serde_json::Value = serde_json::from_slice(&run(&["--json"])).unwrap();
    let rows = report["rows"].as_array().unwrap();
    // Two settings times two seeds, the seeds innermost.
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[1]["seed"], 11);
    assert_eq!(rows[2]["settings"]["team.switching_bonus"], 1.0);
    assert_eq!(rows[3]["series"]["by_match"][0]["seed"], 11);
    // A cell is its series: the same as `hymas match` with that configuration.
    let config = dir.join("bonus.toml");
    std::fs::write(&config, "[team]\nswitching_bonus = 1.0\n").unwrap();
    let alone = hymas(&[
        "--config",
        arg(&config),
        "match",
        "--series",
        "3",
        "--seed",
        "11",
        "--minutes",
        "0.2",
        "--json",
    ]);
    let alone: serde_json::Value = serde_json::from_slice(&alone.stdout).unwrap();
    assert_eq!(rows[3]["series"], alone);
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "matches = 2\n[settings]\n\"team.no_such_key\" = [1]\n",
    )
    .unwrap();
    let output = hymas(&["sweep", "run", "--grid", arg(&bad)]);
    let error = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{error}");
    assert!(
        error.contains("team.no_such_key = 1") && error.contains("unknown field"),
        "{error}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
