//! The CSV files of `hymas rbf fit` and `predict`: a bad cell is refused where it is read,
//! with the file, the line and the column, not later in training with no place.

use crate::support;

use support::{hymas, one_clear_error};

fn write(name: &str, text: &[u8]) -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!("hymas-csv-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

/// `hymas rbf fit` on `text`; its one line of error.
fn fit_error(name: &str, text: &[u8]) -> (String, String) {
    let path = write(name, text);
    let out = std::env::temp_dir().join(format!("hymas-csv-{}-{name}.json", std::process::id()));
    let data = path.to_str().unwrap().to_owned();
    let output = hymas(&[
        "rbf",
        "fit",
        "--data",
        &data,
        "--inputs",
        "x",
        "--outputs",
        "y",
        "--centres",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    std::fs::remove_file(&path).ok();
    std::fs::remove_file(&out).ok();
    (one_clear_error(&output), data)
}

#[test]
fn a_huge_finite_cell_names_the_file_line_and_column() {
    // 1e308 is finite, but squaring it in training overflows: before, the error was
    // "invalid training data: a parameter is not finite", with no file, line or column.
    let (error, file) = fit_error("huge.csv", b"x,y\n1,2\n2,3\n3,4\n1e308,5\n4,5\n");
    assert!(error.contains(&file), "{error}");
    assert!(error.contains("line 5"), "{error}");
    assert!(error.contains("column `x`"), "{error}");
    assert!(error.contains("1e308"), "{error}");
    let (error, _) = fit_error("huge-target.csv", b"x,y\n1,2\n2,3\n3,-2e200\n");
    assert!(
        error.contains("line 4") && error.contains("column `y`"),
        "{error}"
    );
}

#[test]
fn invalid_utf8_and_a_ragged_row_name_their_line() {
    let (error, file) = fit_error("utf8.csv", b"x,y\n1,2\n2,\xff\n");
    assert!(error.contains(&file), "{error}");
    assert!(
        error.contains("line 3") && error.contains("column `y`"),
        "{error}"
    );
    let (error, _) = fit_error("ragged.csv", b"x,y\n1,2\n2,3,4\n");
    assert!(error.contains("line 3"), "{error}");
}

#[test]
fn large_but_usable_cells_are_read() {
    let text = "x,y\n1,2\n1e100,-1e100\n";
    let (columns, rows) = hymas_cli::read_columns_from(
        text.as_bytes(),
        "mem.csv",
        &[&["x".to_owned()], &["y".to_owned()]],
    )
    .unwrap();
    assert_eq!(rows, 2);
    assert_eq!(columns, vec![vec![1.0, 1e100], vec![2.0, -1e100]]);
}
