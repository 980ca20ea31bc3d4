//! The `shoot` commands end to end, through the real binary and a real database file.

use crate::support;

use std::path::PathBuf;

use support::{hymas, text, train_success_model};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hymas-shoot-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn collect_train_eval_and_show_work_together() {
    let dir = temp_dir("pipeline");
    let db = dir.join("shots.db");
    let db = db.to_str().unwrap();
    let collect = hymas(&[
        "shoot", "collect", "--trials", "120", "--seed", "3", "--db", db,
    ]);
    assert!(collect.status.success(), "{}", text(&collect.stderr));
    assert!(
        text(&collect.stdout).contains("stored as experiment 1"),
        "{}",
        text(&collect.stdout)
    );

    let model = train_success_model(&dir, db);
    evaluate_with(&model, db);
    show_trials(db);
}

/// `shoot eval` with `model`, with the wrong policy for it, and without it.
fn evaluate_with(model: &std::path::Path, db: &str) {
    let eval = hymas(&[
        "shoot",
        "eval",
        "--policy",
        "rbf-success",
        "--model",
        model.to_str().unwrap(),
        "--trials",
        "40",
        "--db",
        db,
    ]);
    assert!(eval.status.success(), "{}", text(&eval.stderr));
    assert!(
        text(&eval.stdout).starts_with("rbf-success: "),
        "{}",
        text(&eval.stdout)
    );

    let wrong = hymas(&[
        "shoot",
        "eval",
        "--policy",
        "rbf-paper",
        "--model",
        model.to_str().unwrap(),
        "--db",
        db,
    ]);
    assert_eq!(wrong.status.code(), Some(2));
    assert!(
        text(&wrong.stderr).contains("not rbf-paper"),
        "{}",
        text(&wrong.stderr)
    );
    let missing = hymas(&["shoot", "eval", "--policy", "rbf-paper", "--db", db]);
    assert!(
        text(&missing.stderr).contains("needs --model"),
        "{}",
        text(&missing.stderr)
    );
}

/// `shoot show` of a stored trial, and of a trial of an experiment that is not there.
fn show_trials(db: &str) {
    let show = hymas(&[
        "shoot",
        "show",
        "--experiment",
        "2",
        "--trial",
        "5",
        "--db",
        db,
    ]);
    assert!(show.status.success(), "{}", text(&show.stderr));
    let out = text(&show.stdout);
    assert!(
        out.contains("stored: ") && out.contains("re-run: "),
        "{out}"
    );
    let unknown = hymas(&[
        "shoot",
        "show",
        "--experiment",
        "9",
        "--trial",
        "0",
        "--db",
        db,
    ]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(
        text(&unknown.stderr).contains("no experiment 9"),
        "{}",
        text(&unknown.stderr)
    );
}

#[test]
fn reproduce_json_has_the_documented_keys_and_writes_figures() {
    let dir = temp_dir("reproduce");
    let db = dir.join("r.db");
    let figures = dir.join("figures");
    let output = hymas(&[
        "shoot",
        "reproduce",
        "--json",
        "--collect-trials",
        "150",
        "--eval-trials",
        "60",
        "--db",
        db.to_str().unwrap(),
        "--figures",
        figures.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    for key in ["successes", "trials", "rate", "ci95_low", "ci95_high"] {
        assert!(
            report["collection"][key].is_number(),
            "collection.{key}: {report}"
        );
    }
    assert_eq!(report["collection"]["trials"], 150);
    for policy in ["random", "center", "gap", "rbf-paper", "rbf-success"] {
        let p = &report["policies"][policy];
        for key in [
            "successes",
            "trials",
            "rate",
            "ci95_low",
            "ci95_high",
            "successes_300",
            "rate_300",
        ] {
            assert!(p[key].is_number(), "policies.{policy}.{key}: {report}");
        }
        assert_eq!(p["trials"], 60);
    }
    for other in ["random", "center", "gap", "rbf-paper"] {
        let p = report["mcnemar_p"][other].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&p));
    }
    for name in [
        "fig5-successful-shots.svg",
        "policies.svg",
        "rbf-success-probability.svg",
    ] {
        let svg = std::fs::read_to_string(figures.join(name)).unwrap();
        assert!(svg.starts_with("<svg") && svg.len() > 2000, "{name}");
    }
}

#[test]
fn a_corrupt_database_is_one_clear_error() {
    let dir = temp_dir("corrupt");
    let db = dir.join("bad.db");
    std::fs::write(&db, "not a database at all".repeat(200)).unwrap();
    let output = hymas(&[
        "shoot",
        "collect",
        "--trials",
        "5",
        "--db",
        db.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(2));
    let message = text(&output.stderr);
    assert!(
        message.contains("bad.db") && message.contains("not a hymas database"),
        "{message}"
    );
    assert_eq!(message.trim().lines().count(), 1, "{message}");
}

#[test]
fn variants_print_one_row_each_and_a_bad_variant_is_named() {
    let dir = temp_dir("variants");
    let db = dir.join("v.db");
    let db = db.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec![
            "shoot",
            "variants",
            "--collect-trials",
            "150",
            "--eval-trials",
            "40",
            "--db",
            db,
        ];
        args.extend_from_slice(extra);
        hymas(&args)
    };
    let table = run(&["--variant", "headings", "--variant", "step3"]);
    assert!(table.status.success(), "{}", text(&table.stderr));
    let stdout = text(&table.stdout);
    let rows: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| variant"))
        .map(|l| l.split('|').nth(1).unwrap().trim())
        .collect();
    assert_eq!(rows, ["random", "paper", "headings", "step3"], "{stdout}");

    let json = run(&[
        "--json",
        "--variant",
        "no-mirror",
        "--scenarios",
        "collection",
    ]);
    assert!(json.status.success(), "{}", text(&json.stderr));
    let report: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(report["scenarios"], "collection");
    assert_eq!(report["random"]["trials"], 40);
    assert!(report["random"]["successes"].as_u64() <= report["collection"]["successes"].as_u64());
    let variants = report["variants"].as_array().unwrap();
    assert_eq!(variants.len(), 2);
    assert_eq!(variants[1]["variant"], "no-mirror");
    for key in ["against_paper", "over_random"] {
        for end in ["difference", "ci95_low", "ci95_high"] {
            assert!(variants[1][key][end].is_number(), "{key}.{end}: {report}");
        }
    }

    let bad = run(&["--variant", "mirrored"]);
    assert_eq!(bad.status.code(), Some(2));
    let message = text(&bad.stderr);
    assert!(
        message.contains("mirrored") && message.contains("no-mirror"),
        "{message}"
    );

    // A variant is rbf-paper's: rbf-success refuses one, in one line.
    let out = dir.join("m.json");
    let train = hymas(&[
        "shoot",
        "train",
        "--policy",
        "rbf-success",
        "--paper-variant",
        "headings",
        "--out",
        out.to_str().unwrap(),
        "--db",
        db,
    ]);
    assert_eq!(train.status.code(), Some(2));
    let message = text(&train.stderr);
    assert!(message.contains("rbf-paper's"), "{message}");
    assert_eq!(message.trim().lines().count(), 1, "{message}");
    assert!(!out.exists());
}

#[test]
fn learn_json_has_the_documented_keys_and_a_bad_schedule_is_refused() {
    let dir = temp_dir("learn");
    let db = dir.join("l.db");
    let db = db.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec![
            "shoot",
            "learn",
            "--trials",
            "90",
            "--retrain-every",
            "45",
            "--eval-trials",
            "30",
            "--offline-trials",
            "80",
            "--db",
            db,
        ];
        args.extend_from_slice(extra);
        hymas(&args)
    };
    let output = run(&["--json"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let curve = report["curve"].as_array().unwrap();
    assert_eq!(curve.len(), 2, "{report}");
    for point in curve {
        for key in ["trials", "rate", "explored", "model_version"] {
            assert!(point[key].is_number(), "curve.{key}: {report}");
        }
    }
    for key in ["final_rate", "offline_rate", "learning"] {
        assert_eq!(
            report[key]["trials"],
            if key == "learning" { 90 } else { 30 }
        );
    }
    let p = report["mcnemar_p"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&p));
    assert!(report["difference"]["difference"].is_number());

    let figure = dir.join("curve.svg");
    let table = run(&["--figure", figure.to_str().unwrap()]);
    assert!(table.status.success(), "{}", text(&table.stderr));
    let svg = std::fs::read_to_string(&figure).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("offline rbf-success"),
        "{svg}"
    );
    let not_svg = run(&["--figure", dir.join("curve.png").to_str().unwrap()]);
    assert_eq!(not_svg.status.code(), Some(2));
    assert!(text(&not_svg.stderr).contains("name a .svg file"));
    let stdout = text(&table.stdout);
    assert!(
        stdout.contains("| 1..45 ") && stdout.contains("offline rbf-success:"),
        "{stdout}"
    );

    let bad = run(&["--explore-floor", "1.5"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        text(&bad.stderr).contains("--explore-floor"),
        "{}",
        text(&bad.stderr)
    );

    // Too few shots to fit the first model: one line that says which flag to raise.
    let early = hymas(&[
        "shoot",
        "learn",
        "--trials",
        "20",
        "--retrain-every",
        "20",
        "--db",
        db,
    ]);
    assert_eq!(early.status.code(), Some(2));
    let message = text(&early.stderr);
    assert!(message.contains("--retrain-every"), "{message}");
    assert_eq!(message.trim().lines().count(), 1, "{message}");
}

#[test]
fn a_small_collection_trains_on_every_seed_tried() {
    // With 100-200 trials the factored model's largest settings once asked for more
    // centres than an outer fold's shots had rows (seed 5 at 100 trials, seed 4 at 200).
    let dir = temp_dir("small-collection");
    for (seed, trials) in [("5", "100"), ("4", "200")] {
        let db = dir.join(format!("s{seed}.db"));
        let output = hymas(&[
            "shoot",
            "reproduce",
            "--seed",
            seed,
            "--collect-trials",
            trials,
            "--eval-trials",
            "40",
            "--json",
            "--db",
            db.to_str().unwrap(),
            "--figures",
            dir.join(format!("f{seed}")).to_str().unwrap(),
        ]);
        assert!(
            output.status.success(),
            "seed {seed}: {}",
            text(&output.stderr)
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
