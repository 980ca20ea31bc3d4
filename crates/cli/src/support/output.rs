//! The files commands write, checked before any work: an output may not be the database or
//! an input of the same command, and an existing file must be of the kind the command
//! writes, unless `--force`; its folder must take a new file. Files are then written whole
//! ([`hymas_lab::write_whole`]).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::bail;

/// What a command writes.
#[derive(Debug, Clone)]
pub enum Kind {
    /// A model JSON file (`format_version` at the top).
    Model,
    /// A replay (its first line a replay header).
    Replay,
    /// An SVG figure.
    Svg,
    /// A team process's events (JSON lines), appended to.
    #[cfg(feature = "net")]
    Events,
    /// A CSV file whose header is exactly these columns.
    Csv(Vec<String>),
    /// A part of a series (`hymas match --part`).
    Part,
    /// A learning team's knowledge (`hymas match --save-knowledge`).
    Knowledge,
}

impl Kind {
    fn name(&self) -> &'static str {
        match self {
            Kind::Model => "a model (JSON)",
            Kind::Replay => "a replay",
            Kind::Svg => "an SVG figure",
            #[cfg(feature = "net")]
            Kind::Events => "an events file",
            Kind::Csv(_) => "a CSV of the columns this command writes",
            Kind::Part => "a part file",
            Kind::Knowledge => "a knowledge file",
        }
    }
}

/// What an existing file looks like.
#[derive(Debug, PartialEq, Eq)]
enum Found {
    Empty,
    Database,
    Replay,
    Model,
    Svg,
    Part,
    Knowledge,
    #[cfg(feature = "net")]
    Events,
    /// Anything else, by its first line (a CSV's header).
    Text(String),
}

impl Found {
    fn describe(&self) -> &'static str {
        match self {
            Found::Empty => "empty",
            Found::Database => "a SQLite database",
            Found::Replay => "a replay",
            Found::Model => "a model (JSON)",
            Found::Svg => "an SVG figure",
            Found::Part => "a part file",
            Found::Knowledge => "a knowledge file",
            #[cfg(feature = "net")]
            Found::Events => "an events file",
            Found::Text(_) => "a file of another kind",
        }
    }

    fn is(&self, kind: &Kind) -> bool {
        match (self, kind) {
            (Found::Empty, _) => true,
            (Found::Model, Kind::Model)
            | (Found::Replay, Kind::Replay)
            | (Found::Svg, Kind::Svg)
            | (Found::Part, Kind::Part)
            | (Found::Knowledge, Kind::Knowledge) => true,
            #[cfg(feature = "net")]
            (Found::Events, Kind::Events) => true,
            (Found::Text(first_line), Kind::Csv(columns)) => first_line
                .split(',')
                .map(str::trim)
                .eq(columns.iter().map(String::as_str)),
            _ => false,
        }
    }
}

/// Looks at the start of an existing file.
fn look_at(path: &Path) -> std::io::Result<Found> {
    let mut head = Vec::new();
    std::fs::File::open(path)?
        .take(1 << 20)
        .read_to_end(&mut head)?;
    if head.is_empty() {
        return Ok(Found::Empty);
    }
    if head.starts_with(b"SQLite format 3\0") {
        return Ok(Found::Database);
    }
    let text = String::from_utf8_lossy(&head);
    let first_line = text.lines().next().unwrap_or("");
    if serde_json::from_str::<hymas_sim::ReplayHeader>(first_line).is_ok() {
        return Ok(Found::Replay);
    }
    // Without `net` an events file reads as a file of another kind: refused all the same.
    #[cfg(feature = "net")]
    if serde_json::from_str::<hymas_net::process::Event>(first_line).is_ok() {
        return Ok(Found::Events);
    }
    let trimmed = text.trim_start();
    if first_line.starts_with('{') && first_line.contains("\"hymas_part\":") {
        return Ok(Found::Part);
    }
    if trimmed.starts_with("{\"format\":\"hymas-knowledge\"") {
        return Ok(Found::Knowledge);
    }
    if trimmed.starts_with('{') && text.contains("\"format_version\"") {
        return Ok(Found::Model);
    }
    if (trimmed.starts_with("<svg") || trimmed.starts_with("<?xml")) && text.contains("<svg") {
        return Ok(Found::Svg);
    }
    Ok(Found::Text(first_line.to_owned()))
}

/// The path as it would be opened: absolute, its folder's symlinks resolved.
fn resolved(path: &Path) -> PathBuf {
    if let Ok(full) = std::fs::canonicalize(path) {
        return full;
    }
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    match (std::fs::canonicalize(folder), path.file_name()) {
        (Ok(folder), Some(name)) => folder.join(name),
        _ => path.to_owned(),
    }
}

/// The `--config` file of this run, an input of every command.
static CONFIG_FILE: Mutex<Option<PathBuf>> = Mutex::new(None);

/// Makes `path` (the `--config` file) an input no output may replace.
pub fn protect_config(path: Option<&Path>) {
    *CONFIG_FILE.lock().unwrap_or_else(|e| e.into_inner()) = path.map(Path::to_path_buf);
}

/// [`check`] for a figure: `path` also has to be named `.svg`.
pub fn check_svg(
    flag: &str,
    path: &Path,
    others: &[(&str, &Path)],
    force: bool,
) -> anyhow::Result<()> {
    if path.extension().is_none_or(|e| e != "svg") {
        bail!(
            "{flag} {}: the figure is SVG; name a .svg file",
            path.display()
        );
    }
    check(flag, path, &Kind::Svg, others, force)
}

/// Checks, before any work, that `flag`'s `path` may receive a file of `kind`: not one of
/// `others` (the database, the command's inputs, each with its flag) nor the `--config`
/// file, not an existing file of another kind, and in a folder that takes a new file.
/// `--force` lifts the first two.
pub fn check(
    flag: &str,
    path: &Path,
    kind: &Kind,
    others: &[(&str, &Path)],
    force: bool,
) -> anyhow::Result<()> {
    let shown = path.display();
    if !force {
        let target = resolved(path);
        let config = CONFIG_FILE
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        let config = config.as_deref().map(|p| ("--config", p));
        if let Some((other, _)) = others
            .iter()
            .copied()
            .chain(config)
            .find(|(_, p)| resolved(p) == target)
        {
            bail!(
                "{flag} {shown} is also {other}: writing it would destroy it (give --force to \
                 replace it anyway)"
            );
        }
        match std::fs::metadata(path) {
            Ok(metadata) if metadata.is_dir() => bail!("{flag} {shown} is a folder"),
            Ok(_) => {
                let found = look_at(path)
                    .map_err(|e| anyhow::anyhow!("{flag} {shown} cannot be read: {e}"))?;
                if !found.is(kind) {
                    bail!(
                        "{flag} {shown} exists and is {}, not {}: refused (give --force to \
                         replace it)",
                        found.describe(),
                        kind.name()
                    );
                }
            }
            Err(_) => {}
        }
    }
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    tempfile::Builder::new()
        .prefix(".hymas-check-")
        .tempfile_in(folder)
        .map_err(|e| {
            anyhow::anyhow!("{flag} {shown}: cannot write in {}: {e}", folder.display())
        })?;
    Ok(())
}

/// Writes `bytes` to `path` whole, naming `flag` if that fails.
pub fn write(flag: &str, path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    hymas_lab::write_whole(path, bytes)
        .map_err(|e| anyhow::anyhow!("{flag} {}: cannot write it: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_told_apart_by_their_start() {
        let folder = tempfile::tempdir().unwrap();
        let file = |name: &str, text: &[u8]| {
            let path = folder.path().join(name);
            std::fs::write(&path, text).unwrap();
            path
        };
        let cases = [
            (file("db", b"SQLite format 3\0rest"), Found::Database),
            (
                file("model.json", b"{\"format_version\": 1, \"x\": 2}"),
                Found::Model,
            ),
            (file("fig.svg", b"<svg xmlns=\"...\">"), Found::Svg),
            (file("out.csv", b"a, b\n1,2\n"), Found::Text("a, b".into())),
            (file("empty", b""), Found::Empty),
        ];
        for (path, found) in cases {
            assert_eq!(look_at(&path).unwrap(), found, "{}", path.display());
        }
        let csv = look_at(&folder.path().join("out.csv")).unwrap();
        assert!(csv.is(&Kind::Csv(vec!["a".into(), "b".into()])));
        assert!(!csv.is(&Kind::Csv(vec!["a".into()])));
        assert!(!csv.is(&Kind::Model));
    }

    #[test]
    fn an_output_that_is_an_input_or_another_kind_is_refused_unless_forced() {
        let folder = tempfile::tempdir().unwrap();
        let db = folder.path().join("hymas.db");
        std::fs::write(&db, b"SQLite format 3\0").unwrap();
        let others = [("the database (--db)", db.as_path())];
        let error = check("--out", &db, &Kind::Model, &others, false).unwrap_err();
        assert!(
            error.to_string().contains("is also the database (--db)"),
            "{error}"
        );
        let via_dot = folder.path().join(".").join("hymas.db");
        assert!(check("--out", &via_dot, &Kind::Model, &others, false).is_err());
        let error = check("--out", &db, &Kind::Model, &[], false).unwrap_err();
        assert!(
            error
                .to_string()
                .contains("is a SQLite database, not a model"),
            "{error}"
        );
        check("--out", &db, &Kind::Model, &others, true).unwrap();
        let new = folder.path().join("new.json");
        check("--out", &new, &Kind::Model, &others, false).unwrap();
        let nowhere = folder.path().join("no/such/new.json");
        let error = check("--out", &nowhere, &Kind::Model, &[], true).unwrap_err();
        assert!(error.to_string().contains("cannot write in"), "{error}");
    }
}
