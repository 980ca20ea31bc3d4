//! `hymas rbf fit` and `hymas rbf predict`: train a Gaussian RBF network from a CSV file and
//! predict with a saved one. Parsing and printing only; the work is in `hymas-rbf`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::{Args, Subcommand, ValueEnum};
use hymas_rbf::{
    CvReport, Dataset, FineTuneParams, FineTuneValidParams, Fit, GridBase, GridSearchParams,
    HybridParams, LogisticParams, OlsParams, OutputKind, ParamGuard, RbfError, RbfNetwork,
    WidthRule, cross_validate, score,
};

use hymas_watch::Watch;

use crate::support::interrupt;
use crate::support::output::{self, Kind};
use crate::support::say::tell;

/// `hymas rbf ...`
#[derive(Debug, Subcommand)]
pub enum RbfCommand {
    /// Train a network on a CSV file (header row required) and save it as JSON.
    Fit(FitArgs),
    /// Predict with a saved network; writes one CSV column per output.
    Predict(PredictArgs),
}

/// Training method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// k-means++ centres, a width rule and ridge least squares.
    Hybrid,
    /// Orthogonal least squares forward selection of centres among the samples.
    Ols,
}

/// Flags of `hymas rbf fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Training CSV file with a header row.
    #[arg(long, value_name = "FILE")]
    data: PathBuf,
    /// Input column names, comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
    inputs: Vec<String>,
    /// Output column names, comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
    outputs: Vec<String>,
    /// Training method.
    #[arg(long, value_enum, default_value_t = Method::Hybrid)]
    method: Method,
    /// Number of centres M (OLS: the most it may select). Default 50, or chosen by the grid
    /// search when --cv is given.
    #[arg(long)]
    centres: Option<usize>,
    /// k-fold cross-validation; with --method hybrid and no --centres, a grid search over M,
    /// width scale and ridge picks the settings.
    #[arg(long, value_name = "K")]
    cv: Option<usize>,
    /// Multiplier of Haykin's width d_max / sqrt(2M) (> 0).
    #[arg(long, default_value_t = 4.0, allow_negative_numbers = true)]
    width_scale: f64,
    /// Ridge penalty on the output weights (>= 0). Default 1e-6, or 1e-3 with --classify,
    /// where a separable training set would otherwise give overconfident probabilities.
    #[arg(long, allow_negative_numbers = true)]
    ridge: Option<f64>,
    /// OLS stopping tolerance: stop when the unexplained fraction falls below it.
    #[arg(long, default_value_t = 1e-3)]
    tolerance: f64,
    /// After hybrid training, this many gradient steps on centres, widths and weights.
    #[arg(long, value_name = "EPOCHS")]
    fine_tune: Option<usize>,
    /// Classification: logistic outputs (targets must be 0 or 1), fitted by IRLS.
    #[arg(long)]
    classify: bool,
    /// Seed of every random draw (k-means++, fold split, candidate sample).
    #[arg(long, default_value_t = 0, value_parser = crate::support::number_arg::seed)]
    seed: u64,
    /// Where to write the model (JSON).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Write --out even over the data or a file that is not a model.
    #[arg(long)]
    force: bool,
}

/// Flags of `hymas rbf predict`.
#[derive(Debug, Args)]
pub struct PredictArgs {
    /// A model written by `hymas rbf fit`.
    #[arg(long, value_name = "FILE")]
    model: PathBuf,
    /// CSV file with a header row holding the model's input columns.
    #[arg(long, value_name = "FILE")]
    data: PathBuf,
    /// Where to write predictions (CSV); standard output if absent.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write --out even over an input or a file that is not a CSV of the model's outputs.
    #[arg(long)]
    force: bool,
}

pub fn run(command: RbfCommand) -> anyhow::Result<ExitCode> {
    match command {
        RbfCommand::Fit(args) => fit(args),
        RbfCommand::Predict(args) => predict(args),
    }
}

/// The columns `wanted` of a CSV file, row-major, plus the number of rows. Every failure
/// names the file, and the line and column for a bad cell.
pub fn read_columns(path: &Path, wanted: &[&[String]]) -> anyhow::Result<(Vec<Vec<f64>>, usize)> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
    read_columns_from(file, &path.display().to_string(), wanted)
}

/// The largest magnitude a cell may have. Training squares differences of values and sums
/// them over columns and rows; from about 1e150 that overflows to infinity and fails far
/// from the cell that caused it, so cells are kept well below.
pub const MAX_CELL_MAGNITUDE: f64 = 1e100;

/// [`read_columns`] over CSV text from `input`; `name` (the file's name) starts every error.
pub fn read_columns_from(
    input: impl std::io::Read,
    name: &str,
    wanted: &[&[String]],
) -> anyhow::Result<(Vec<Vec<f64>>, usize)> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(input);
    let header = reader
        .headers()
        .with_context(|| format!("{name}: cannot read the header row"))?
        .clone();
    let mut index = Vec::new();
    for group in wanted {
        let mut columns = Vec::new();
        for column in *group {
            let Some(i) = header.iter().position(|h| h == column) else {
                bail!(
                    "{name} has no column `{column}` (its columns: {})",
                    header.iter().collect::<Vec<_>>().join(", ")
                );
            };
            columns.push(i);
        }
        index.push(columns);
    }
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); wanted.len()];
    let mut rows = 0;
    for record in reader.records() {
        let record = record.map_err(|error| malformed(name, &header, error))?;
        let line = record.position().map_or(0, |p| p.line());
        for (columns, out) in index.iter().zip(&mut values) {
            for &i in columns {
                out.push(cell_value(
                    name,
                    line,
                    &header[i],
                    record.get(i).unwrap_or(""),
                )?);
            }
        }
        rows += 1;
    }
    if rows == 0 {
        bail!("{name} has a header but no data rows");
    }
    Ok((values, rows))
}

/// The number in `cell`, at `line` of column `column` of file `name`: finite and at most
/// [`MAX_CELL_MAGNITUDE`] in size.
fn cell_value(name: &str, line: u64, column: &str, cell: &str) -> anyhow::Result<f64> {
    let place = || format!("{name} line {line}: column `{column}`");
    let value: f64 = cell
        .parse()
        .map_err(|_| anyhow::anyhow!("{}: `{cell}` is not a number", place()))?;
    if !value.is_finite() {
        bail!("{}: `{cell}` is not a finite number", place());
    }
    if value.abs() > MAX_CELL_MAGNITUDE {
        bail!(
            "{}: `{cell}` is too large to compute with (at most {MAX_CELL_MAGNITUDE:e} in size)",
            place()
        );
    }
    Ok(value)
}

/// A row the CSV reader refused, named by its line and, for a bad field, its column.
fn malformed(name: &str, header: &csv::StringRecord, error: csv::Error) -> anyhow::Error {
    let line = error.position().map(csv::Position::line);
    let column = match error.kind() {
        csv::ErrorKind::Utf8 { err, .. } => header.get(err.field()),
        _ => None,
    };
    let place = match (line, column) {
        (Some(line), Some(column)) => format!("{name} line {line}: column `{column}`"),
        (Some(line), None) => format!("{name} line {line}"),
        _ => name.to_owned(),
    };
    anyhow::Error::new(error).context(format!("{place}: malformed row"))
}

fn print_cv(label: &str, report: &CvReport) {
    for f in &report.folds {
        match (f.log_loss, f.accuracy) {
            (Some(l), Some(a)) => tell!(
                "  fold {}: {} samples, log-loss {l:.4}, accuracy {a:.4}",
                f.fold,
                f.samples
            ),
            _ => tell!(
                "  fold {}: {} samples, RMSE {:.5}",
                f.fold,
                f.samples,
                f.rmse
            ),
        }
    }
    match (report.mean_log_loss(), report.mean_accuracy()) {
        (Some(l), Some(a)) => tell!("{label}: mean log-loss {l:.4}, mean accuracy {a:.4}"),
        _ => tell!("{label}: mean RMSE {:.5}", report.mean_rmse()),
    }
}

fn fit(args: FitArgs) -> anyhow::Result<ExitCode> {
    output::check(
        "--out",
        &args.out,
        &Kind::Model,
        &[("--data", &args.data)],
        args.force,
    )?;
    let (columns, rows) = read_columns(&args.data, &[&args.inputs, &args.outputs])?;
    let [inputs, targets]: [Vec<f64>; 2] = columns
        .try_into()
        .map_err(|_| anyhow::anyhow!("internal: two column groups"))?;
    let data = Dataset::new(args.inputs.len(), args.outputs.len(), inputs, targets)?;
    // With fixed settings, --cv reports how they generalise before the final fit.
    let folds = args
        .cv
        .filter(|_| args.centres.is_some() || args.method == Method::Ols);
    let trainer = trainer(&args, &data, rows, 1 + folds.unwrap_or(0))?;
    if args.fine_tune.is_some() {
        interrupt::catch("step");
    }
    let fitted = folds
        .map(|k| {
            let report = cross_validate(trainer.as_fit(), &data, k, args.seed)?;
            print_cv(&format!("{k}-fold cross-validation"), &report);
            Ok(())
        })
        .transpose()
        .and_then(|_| trainer.as_fit().fit(&data));
    let net = match fitted {
        Err(RbfError::Interrupted) => {
            trainer.finish();
            tell!("interrupted: no model written");
            return Ok(interrupt::exit_code());
        }
        fitted => fitted?.with_names(args.inputs.clone(), args.outputs.clone())?,
    };
    trainer.finish();
    let train = score(&net, &data, 0)?;
    match net.output_kind() {
        OutputKind::Linear => tell!(
            "fitted {} centres on {rows} samples: training RMSE {:.5}",
            net.n_centres(),
            train.rmse
        ),
        OutputKind::Logistic => tell!(
            "fitted {} centres on {rows} samples: training log-loss {:.4}, accuracy {:.4}",
            net.n_centres(),
            train.log_loss.unwrap_or(f64::NAN),
            train.accuracy.unwrap_or(f64::NAN)
        ),
    }
    output::write("--out", &args.out, net.to_json()?.as_bytes())?;
    tell!("model written to {}", args.out.display());
    if let Some(steps) = trainer.interrupted_after() {
        tell!(
            "interrupted: fine-tuning stopped after {steps} of {} steps; the model written is \
             the best it had seen",
            args.fine_tune.unwrap_or(0) + 1
        );
        return Ok(interrupt::exit_code());
    }
    Ok(ExitCode::SUCCESS)
}

/// The trainer `rbf fit` runs: fine-tuning is watched, with a progress bar and Ctrl-C.
enum Trainer {
    Plain(Box<dyn Fit>),
    Tuning(WatchedTuning),
}

impl Trainer {
    fn as_fit(&self) -> &dyn Fit {
        match self {
            Trainer::Plain(fit) => fit.as_ref(),
            Trainer::Tuning(tuning) => tuning,
        }
    }

    /// The steps the last fine-tuning took, when Ctrl-C stopped it.
    fn interrupted_after(&self) -> Option<usize> {
        match self {
            Trainer::Tuning(tuning) => tuning.interrupted_after.get(),
            Trainer::Plain(_) => None,
        }
    }

    fn finish(&self) {
        if let Trainer::Tuning(tuning) = self {
            tuning.bar.finish_and_clear();
        }
    }
}

/// Fine-tuning with one progress bar over every fit (the folds of --cv, then the final one).
struct WatchedTuning {
    params: FineTuneValidParams,
    bar: indicatif::ProgressBar,
    interrupted_after: std::cell::Cell<Option<usize>>,
}

impl WatchedTuning {
    fn new(params: FineTuneValidParams, fits: usize) -> Self {
        let bar = indicatif::ProgressBar::new((params.steps() * fits) as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "fine-tuning [{bar:40}] {pos}/{len} steps, objective {msg}, {eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Self {
            params,
            bar,
            interrupted_after: std::cell::Cell::new(None),
        }
    }
}

impl Fit for WatchedTuning {
    fn fit(&self, data: &Dataset) -> hymas_rbf::Result<RbfNetwork> {
        if interrupt::requested() {
            return Err(RbfError::Interrupted);
        }
        let tuned = self.params.fit_watched(data, self)?;
        self.interrupted_after
            .set(tuned.interrupted.then_some(tuned.steps));
        Ok(tuned.network)
    }
}

impl Watch<f64> for WatchedTuning {
    fn done(&self, objective: &f64) {
        self.bar.inc(1);
        self.bar.set_message(format!("{objective:.3e}"));
    }

    fn stopped(&self) -> bool {
        interrupt::requested()
    }
}

/// The checked trainer the flags ask for, on `rows` samples of `data`.
/// `fits` is how many times it will be fitted, for the progress bar.
fn trainer(args: &FitArgs, data: &Dataset, rows: usize, fits: usize) -> anyhow::Result<Trainer> {
    let hybrid = HybridParams::new(args.centres.unwrap_or(50.min(rows)))
        .width_rule(WidthRule::Haykin)
        .width_scale(args.width_scale)
        .ridge(
            args.ridge
                .unwrap_or(if args.classify { 1e-3 } else { 1e-6 }),
        )
        .seed(args.seed);
    if args.classify && (args.method == Method::Ols || args.fine_tune.is_some()) {
        bail!("--classify works with --method hybrid and without --fine-tune");
    }
    let plain = Trainer::Plain;
    Ok(match args.method {
        Method::Hybrid if args.cv.is_some() && args.centres.is_none() => {
            searched_trainer(args, data, hybrid)?
        }
        Method::Hybrid if args.classify => plain(Box::new(LogisticParams::new(hybrid).check()?)),
        Method::Hybrid => match args.fine_tune {
            Some(epochs) => Trainer::Tuning(WatchedTuning::new(
                FineTuneParams::new(hybrid).epochs(epochs).check()?,
                fits,
            )),
            None => plain(Box::new(hybrid.check()?)),
        },
        Method::Ols => {
            if args.fine_tune.is_some() {
                bail!("--fine-tune works with --method hybrid only");
            }
            let ols = OlsParams {
                max_centres: args.centres.unwrap_or(50.min(rows)),
                tolerance: args.tolerance,
                width_scale: args.width_scale,
                ridge: args.ridge.unwrap_or(1e-6),
                seed: args.seed,
                ..OlsParams::default()
            };
            plain(Box::new(ols.check()?))
        }
    })
}

/// The trainer a grid search around `hybrid` chooses, after printing every setting's score.
fn searched_trainer(
    args: &FitArgs,
    data: &Dataset,
    hybrid: HybridParams,
) -> anyhow::Result<Trainer> {
    let base = if args.classify {
        GridBase::Logistic(LogisticParams::new(hybrid))
    } else {
        GridBase::Hybrid(hybrid)
    };
    let grid = GridSearchParams {
        folds: args.cv.unwrap_or(5),
        seed: args.seed,
        base,
        ..GridSearchParams::default()
    };
    let grid = grid.check()?;
    let bar = indicatif::ProgressBar::new(grid.combinations(data) as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "grid search {bar:30} {pos}/{len} settings, {elapsed} elapsed",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let report = grid.run(data, &mut |done, _| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    for p in &report.points {
        tell!(
            "  M {:>4}  width scale {:>5}  ridge {:>7.0e}  mean score {:.5}",
            p.centres,
            p.width_scale,
            p.ridge,
            p.cv.objective()
        );
    }
    let best = &report.points[report.best];
    print_cv(
        &format!(
            "best: M {}, width scale {}, ridge {:e}",
            best.centres, best.width_scale, best.ridge
        ),
        &best.cv,
    );
    let chosen = report.best_trainer.hidden().clone();
    Ok(match (args.fine_tune, report.best_trainer) {
        (Some(epochs), GridBase::Hybrid(h)) => Trainer::Tuning(WatchedTuning::new(
            FineTuneParams::new(h).epochs(epochs).check()?,
            1,
        )),
        (_, GridBase::Hybrid(h)) => Trainer::Plain(Box::new(h.check()?)),
        (_, GridBase::Logistic(_)) => {
            Trainer::Plain(Box::new(LogisticParams::new(chosen).check()?))
        }
    })
}

/// Shortest round-trip text of a value; scientific notation for tiny or huge magnitudes,
/// which plain `Display` would spell out with a hundred zeros.
fn format_value(v: f64) -> String {
    if v == 0.0 || (1e-5..1e16).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

fn predict(args: PredictArgs) -> anyhow::Result<ExitCode> {
    let net = RbfNetwork::load(&args.model)
        .with_context(|| format!("cannot load model {}", args.model.display()))?;
    if net.input_names().is_empty() || net.output_names().is_empty() {
        bail!(
            "model {} has no column names; train it with `hymas rbf fit`",
            args.model.display()
        );
    }
    if let Some(path) = &args.out {
        let columns = Kind::Csv(net.output_names().to_vec());
        let inputs = [
            ("--model", args.model.as_path()),
            ("--data", args.data.as_path()),
        ];
        output::check("--out", path, &columns, &inputs, args.force)?;
    }
    let inputs_only = read_columns(&args.data, &[net.input_names()])?;
    // When the file also holds the outputs, report how well they are predicted.
    let with_targets = read_columns(&args.data, &[net.input_names(), net.output_names()]).ok();
    let (mut columns, rows) = inputs_only;
    let x = columns.remove(0);
    let predicted = net.predict(&x)?;

    let mut text = net.output_names().join(",");
    text.push('\n');
    for row in predicted.chunks_exact(net.n_outputs()) {
        let cells: Vec<String> = row.iter().map(|v| format_value(*v)).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    match &args.out {
        Some(path) => output::write("--out", path, text.as_bytes())?,
        None => std::io::stdout()
            .lock()
            .write_all(text.as_bytes())
            .context("cannot write predictions")?,
    }
    if let Some((columns, _)) = with_targets {
        let data = Dataset::new(
            net.n_inputs(),
            net.n_outputs(),
            columns[0].clone(),
            columns[1].clone(),
        )?;
        let s = score(&net, &data, 0)?;
        match (s.log_loss, s.accuracy) {
            (Some(l), Some(a)) => tell!("{rows} rows: log-loss {l:.4}, accuracy {a:.4}"),
            _ => tell!(
                "{rows} rows: RMSE {:.5} against the file's output columns",
                s.rmse
            ),
        }
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> PathBuf {
        let path =
            std::env::temp_dir().join(format!("hymas-rbf-cli-{}-{name}", std::process::id()));
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn a_malformed_row_is_reported_with_its_line() {
        let path = write("bad.csv", "a,b,y\n1,2,3\n4,oops,6\n");
        let err = read_columns(&path, &[&["a".into(), "b".into()]])
            .unwrap_err()
            .to_string();
        std::fs::remove_file(&path).unwrap();
        assert!(
            err.contains("line 3") && err.contains("`b`") && err.contains("oops"),
            "{err}"
        );
    }

    #[test]
    fn a_short_row_and_a_missing_column_are_errors() {
        let path = write("short.csv", "a,b\n1,2\n3\n");
        let err = format!("{:#}", read_columns(&path, &[&["a".into()]]).unwrap_err());
        assert!(err.contains("line: 3"), "{err}");
        let err = read_columns(&path, &[&["c".into()]])
            .unwrap_err()
            .to_string();
        std::fs::remove_file(&path).unwrap();
        assert!(err.contains("no column `c`"), "{err}");
    }

    #[test]
    fn tiny_values_are_written_compactly_and_round_trip() {
        for v in [5.521522399728565e-104, 0.25, -3.0, 0.0, 1e20] {
            let text = format_value(v);
            assert!(text.len() < 30, "{text}");
            assert_eq!(text.parse::<f64>().unwrap(), v);
        }
    }

    #[test]
    fn columns_are_read_by_name_in_the_order_asked() {
        let path = write("ok.csv", "y, b ,a\n1,2,3\n4,5,6\n");
        let (values, rows) =
            read_columns(&path, &[&["a".into(), "b".into()], &["y".into()]]).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(rows, 2);
        assert_eq!(values, vec![vec![3.0, 2.0, 6.0, 5.0], vec![1.0, 4.0]]);
    }
}
