//! The Gaussian RBF network of eq. (6), with a bias unit and input standardisation.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::dataset::Dataset;
use crate::error::{RbfError, Result};
use crate::gaussian::exp_nonpositive;

/// Version of the JSON model format written by [`RbfNetwork::to_json`]. Bump on any change
/// to [`NetworkFile`]'s meaning; loading refuses other versions rather than guessing.
pub const FORMAT_VERSION: u32 = 1;

/// The name written in every model file, so a stray JSON file is recognised as not ours.
const FORMAT_NAME: &str = "hymas-rbf";

/// What the output units compute from their weighted sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputKind {
    /// Regression: the weighted sum itself, eq. (6).
    Linear,
    /// Classification: the logistic function of the weighted sum, a probability in (0, 1).
    Logistic,
}

/// Gaussian widths sigma, in standardised input units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Widths {
    /// One sigma for every centre.
    Shared(f64),
    /// One sigma per centre, in centre order.
    PerCentre(Vec<f64>),
}

impl Widths {
    /// The sigma of centre `k`.
    pub fn get(&self, k: usize) -> f64 {
        match self {
            Widths::Shared(s) => *s,
            Widths::PerCentre(v) => v[k],
        }
    }
}

/// Per-input affine map `z = (x - mean) / scale` applied before the hidden layer, so one
/// width fits inputs measured in different units. The identity when standardisation is off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Standardiser {
    /// Per-input offset (the training mean).
    pub mean: Vec<f64>,
    /// Per-input divisor (the training standard deviation; 1 for constant inputs).
    pub scale: Vec<f64>,
}

impl Standardiser {
    /// The identity map for `n` inputs.
    pub fn identity(n: usize) -> Self {
        Self {
            mean: vec![0.0; n],
            scale: vec![1.0; n],
        }
    }

    /// Mean and standard deviation of each input column of `data`.
    pub fn fit(data: &Dataset) -> Self {
        let (n, d) = (data.len() as f64, data.n_inputs());
        let mut mean = vec![0.0; d];
        for i in 0..data.len() {
            for (m, x) in mean.iter_mut().zip(data.input(i)) {
                *m += x;
            }
        }
        mean.iter_mut().for_each(|m| *m /= n);
        let mut var = vec![0.0; d];
        for i in 0..data.len() {
            for ((v, x), m) in var.iter_mut().zip(data.input(i)).zip(&mean) {
                *v += (x - m) * (x - m);
            }
        }
        let scale = var
            .iter()
            .map(|v| {
                let s = (v / n).sqrt();
                if s > 1e-12 { s } else { 1.0 }
            })
            .collect();
        Self { mean, scale }
    }

    /// Writes the standardised `x` into `z`.
    pub fn apply(&self, x: &[f64], z: &mut [f64]) {
        for (((z, x), m), s) in z.iter_mut().zip(x).zip(&self.mean).zip(&self.scale) {
            *z = (x - m) / s;
        }
    }
}

/// A trained Gaussian RBF network, eq. (6) with a bias unit:
/// `y_i = out(sum_k w_ik exp(-||z - c_k||^2 / (2 sigma_k^2)) + b_i)`, where `z` is the
/// standardised input and `out` is the identity or the logistic function.
///
/// Built by the trainers ([`HybridParams`](crate::HybridParams), [`OlsParams`](crate::OlsParams),
/// [`FineTuneParams`](crate::FineTuneParams), [`LogisticParams`](crate::LogisticParams)) or
/// loaded from JSON. Prediction checks the input dimension and never panics.
#[derive(Debug, Clone, PartialEq)]
pub struct RbfNetwork {
    n_inputs: usize,
    n_outputs: usize,
    output: OutputKind,
    standardiser: Standardiser,
    /// Row-major, one row of `n_inputs` per centre, in standardised units.
    centres: Vec<f64>,
    widths: Widths,
    /// Row-major, one row of `n_outputs` per centre.
    weights: Vec<f64>,
    bias: Vec<f64>,
    input_names: Vec<String>,
    output_names: Vec<String>,
    /// `-1 / (2 sigma_k^2)` per centre, cached for prediction.
    neg_half_precision: Vec<f64>,
    /// The centres transposed (`n_inputs x M`), cached for prediction.
    centres_by_input: Vec<f64>,
}

/// The JSON layout of a saved network (format version [`FORMAT_VERSION`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct NetworkFile {
    /// Always `"hymas-rbf"`.
    pub format: String,
    /// Always [`FORMAT_VERSION`] when written by this build.
    pub format_version: u32,
    /// Input standardisation.
    pub standardiser: Standardiser,
    /// Centres, one row per centre, standardised units.
    pub centres: Vec<Vec<f64>>,
    /// Gaussian widths, standardised units.
    pub widths: Widths,
    /// Output weights, one row per centre, one column per output.
    pub weights: Vec<Vec<f64>>,
    /// Bias per output.
    pub bias: Vec<f64>,
    /// Output kind.
    pub output: OutputKind,
    /// Input column names (empty if unnamed).
    #[serde(default)]
    pub input_names: Vec<String>,
    /// Output column names (empty if unnamed).
    #[serde(default)]
    pub output_names: Vec<String>,
}

impl RbfNetwork {
    /// Assembles a network from its parts, checking that their shapes agree and widths are
    /// positive. `centres` and `weights` are row-major (`M x n_inputs`, `M x n_outputs`).
    pub fn from_parts(
        standardiser: Standardiser,
        centres: Vec<f64>,
        widths: Widths,
        weights: Vec<f64>,
        bias: Vec<f64>,
        output: OutputKind,
    ) -> Result<Self> {
        let n_inputs = standardiser.mean.len();
        let n_outputs = bias.len();
        let bad = |msg: String| Err(RbfError::InvalidData(msg));
        if n_inputs == 0 || n_outputs == 0 || standardiser.scale.len() != n_inputs {
            return bad("a network needs at least one input and one output".into());
        }
        if centres.len() % n_inputs != 0 {
            return bad(format!(
                "{} centre values do not split into rows of {n_inputs}",
                centres.len()
            ));
        }
        let m = centres.len() / n_inputs;
        if weights.len() != m * n_outputs {
            return bad(format!(
                "{} weights for {m} centres and {n_outputs} outputs",
                weights.len()
            ));
        }
        match &widths {
            Widths::Shared(s) if !(s.is_finite() && *s > 0.0) => {
                return bad(format!("width {s} is not positive"));
            }
            Widths::PerCentre(v) if v.len() != m => {
                return bad(format!("{} widths for {m} centres", v.len()));
            }
            Widths::PerCentre(v) if v.iter().any(|s| !(s.is_finite() && *s > 0.0)) => {
                return bad("a width is not positive".into());
            }
            _ => {}
        }
        let all = standardiser
            .mean
            .iter()
            .chain(&standardiser.scale)
            .chain(&centres)
            .chain(&weights)
            .chain(&bias);
        if all.clone().any(|v| !v.is_finite()) || standardiser.scale.iter().any(|s| *s <= 0.0) {
            return bad("a parameter is not finite (or a scale is not positive)".into());
        }
        let centres_by_input = (0..n_inputs * m)
            .map(|i| centres[(i % m) * n_inputs + i / m])
            .collect();
        let neg_half_precision = (0..m)
            .map(|k| -0.5 / (widths.get(k) * widths.get(k)))
            .collect();
        Ok(Self {
            n_inputs,
            n_outputs,
            standardiser,
            centres,
            widths,
            weights,
            bias,
            output,
            input_names: Vec::new(),
            output_names: Vec::new(),
            neg_half_precision,
            centres_by_input,
        })
    }

    /// Attaches column names (kept in the saved model, used by the CLI to find columns).
    pub fn with_names(mut self, inputs: Vec<String>, outputs: Vec<String>) -> Result<Self> {
        if (!inputs.is_empty() && inputs.len() != self.n_inputs)
            || (!outputs.is_empty() && outputs.len() != self.n_outputs)
        {
            return Err(RbfError::InvalidData(format!(
                "{} input and {} output names for a network with {} inputs and {} outputs",
                inputs.len(),
                outputs.len(),
                self.n_inputs,
                self.n_outputs
            )));
        }
        self.input_names = inputs;
        self.output_names = outputs;
        Ok(self)
    }

    /// The same hidden layer with new output weights, bias and output kind.
    pub(crate) fn with_output(
        self,
        weights: Vec<f64>,
        bias: Vec<f64>,
        output: OutputKind,
    ) -> Result<Self> {
        let (inputs, outputs) = (self.input_names, self.output_names);
        Self::from_parts(
            self.standardiser,
            self.centres,
            self.widths,
            weights,
            bias,
            output,
        )?
        .with_names(inputs, outputs)
    }

    /// The same network with a new hidden layer and output layer (used by fine-tuning).
    pub(crate) fn with_all(
        self,
        centres: Vec<f64>,
        widths: Widths,
        weights: Vec<f64>,
        bias: Vec<f64>,
    ) -> Result<Self> {
        let (inputs, outputs, output) = (self.input_names, self.output_names, self.output);
        Self::from_parts(self.standardiser, centres, widths, weights, bias, output)?
            .with_names(inputs, outputs)
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// Number of hidden (Gaussian) units M, not counting the bias.
    pub fn n_centres(&self) -> usize {
        self.centres.len() / self.n_inputs
    }

    /// Centre `k` in standardised units.
    pub fn centre(&self, k: usize) -> &[f64] {
        &self.centres[k * self.n_inputs..(k + 1) * self.n_inputs]
    }

    /// Centre `k` mapped back to raw input units.
    pub fn centre_raw(&self, k: usize) -> Vec<f64> {
        let s = &self.standardiser;
        self.centre(k)
            .iter()
            .zip(&s.mean)
            .zip(&s.scale)
            .map(|((c, m), sc)| c * sc + m)
            .collect()
    }

    /// The widths, in standardised units.
    pub fn widths(&self) -> &Widths {
        &self.widths
    }

    /// Output weights of centre `k`, one per output.
    pub fn weights(&self, k: usize) -> &[f64] {
        &self.weights[k * self.n_outputs..(k + 1) * self.n_outputs]
    }

    /// Bias per output.
    pub fn bias(&self) -> &[f64] {
        &self.bias
    }

    /// The output kind.
    pub fn output_kind(&self) -> OutputKind {
        self.output
    }

    /// The input standardisation.
    pub fn standardiser(&self) -> &Standardiser {
        &self.standardiser
    }

    /// Input column names (empty if the network was trained without names).
    pub fn input_names(&self) -> &[String] {
        &self.input_names
    }

    /// Output column names (empty if the network was trained without names).
    pub fn output_names(&self) -> &[String] {
        &self.output_names
    }

    /// Hidden-layer activations for a raw input, `h.len() == n_centres()`. Trainers use this
    /// same function so training and prediction cannot drift apart.
    pub(crate) fn hidden_raw(&self, x: &[f64], z: &mut [f64], h: &mut [f64]) {
        self.standardiser.apply(x, z);
        self.hidden_standardised(z, h);
    }

    fn hidden_standardised(&self, z: &[f64], h: &mut [f64]) {
        let d = self.n_inputs;
        for ((h, c), g) in h
            .iter_mut()
            .zip(self.centres.chunks_exact(d))
            .zip(&self.neg_half_precision)
        {
            *h = g * squared_distance(z, c);
        }
        // A separate pass over a plain slice lets the exponentials vectorise.
        h.iter_mut().for_each(|v| *v = exp_nonpositive(*v));
    }

    fn check_dimension(&self, found: usize) -> Result<()> {
        if found != self.n_inputs {
            return Err(RbfError::InputDimension {
                expected: self.n_inputs,
                found,
            });
        }
        Ok(())
    }

    /// Predicts one sample into `out` (`out.len() == n_outputs()`).
    pub fn predict_into(&self, x: &[f64], out: &mut [f64]) -> Result<()> {
        self.check_dimension(x.len())?;
        if out.len() != self.n_outputs {
            return Err(RbfError::InvalidData(format!(
                "output buffer has {} slots but the network has {} outputs",
                out.len(),
                self.n_outputs
            )));
        }
        // Small inputs are standardised on the stack: prediction allocates nothing.
        let mut stack = [0.0; 16];
        let mut heap = Vec::new();
        let z: &mut [f64] = if self.n_inputs <= stack.len() {
            &mut stack[..self.n_inputs]
        } else {
            heap.resize(self.n_inputs, 0.0);
            &mut heap
        };
        self.standardiser.apply(x, z);
        out.copy_from_slice(&self.bias);
        let m = self.n_outputs;
        // Centres in stack-sized chunks: distances (input by input, so the loop runs across
        // centres and vectorises), then exponentials, then weights. The sum over inputs runs
        // in the same order as in `hidden_standardised`, so both give the same bits.
        const CHUNK: usize = 32;
        let mut h = [0.0; CHUNK];
        let n_centres = self.n_centres();
        let mut start = 0;
        while start < n_centres {
            let end = (start + CHUNK).min(n_centres);
            let h = &mut h[..end - start];
            h.fill(0.0);
            for (j, zj) in z.iter().enumerate() {
                let column = &self.centres_by_input[j * n_centres + start..j * n_centres + end];
                for (hk, c) in h.iter_mut().zip(column) {
                    let t = zj - c;
                    *hk += t * t;
                }
            }
            for (hk, g) in h.iter_mut().zip(&self.neg_half_precision[start..end]) {
                *hk = exp_nonpositive(g * *hk);
            }
            for (hk, w) in h
                .iter()
                .zip(self.weights[start * m..end * m].chunks_exact(m))
            {
                for (o, wi) in out.iter_mut().zip(w) {
                    *o += wi * hk;
                }
            }
            start = end;
        }
        if self.output == OutputKind::Logistic {
            out.iter_mut().for_each(|o| *o = logistic(*o));
        }
        Ok(())
    }

    /// Predicts one sample.
    pub fn predict_one(&self, x: &[f64]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.n_outputs];
        self.predict_into(x, &mut out)?;
        Ok(out)
    }

    /// Predicts many samples given row-major inputs; returns row-major outputs.
    pub fn predict(&self, inputs: &[f64]) -> Result<Vec<f64>> {
        if inputs.len() % self.n_inputs != 0 {
            return Err(RbfError::InputDimension {
                expected: self.n_inputs,
                found: inputs.len() % self.n_inputs,
            });
        }
        let rows = inputs.len() / self.n_inputs;
        let mut out = vec![0.0; rows * self.n_outputs];
        for (x, o) in inputs
            .chunks_exact(self.n_inputs)
            .zip(out.chunks_exact_mut(self.n_outputs))
        {
            self.predict_into(x, o)?;
        }
        Ok(out)
    }

    /// Predicts every row of a dataset (whose targets are ignored).
    pub fn predict_dataset(&self, data: &Dataset) -> Result<Vec<f64>> {
        self.check_dimension(data.n_inputs())?;
        self.predict(data.inputs())
    }

    /// The model in its file layout.
    pub fn to_file(&self) -> NetworkFile {
        NetworkFile {
            format: FORMAT_NAME.into(),
            format_version: FORMAT_VERSION,
            standardiser: self.standardiser.clone(),
            centres: self
                .centres
                .chunks_exact(self.n_inputs)
                .map(<[f64]>::to_vec)
                .collect(),
            widths: self.widths.clone(),
            weights: self
                .weights
                .chunks_exact(self.n_outputs)
                .map(<[f64]>::to_vec)
                .collect(),
            bias: self.bias.clone(),
            output: self.output,
            input_names: self.input_names.clone(),
            output_names: self.output_names.clone(),
        }
    }

    /// Rebuilds a model from its file layout, checking version and shapes.
    pub fn from_file(file: NetworkFile) -> Result<Self> {
        if file.format != FORMAT_NAME {
            return Err(RbfError::InvalidData(format!(
                "format is `{}`, expected `{FORMAT_NAME}`",
                file.format
            )));
        }
        if file.format_version != FORMAT_VERSION {
            return Err(RbfError::FormatVersion {
                found: file.format_version,
                supported: FORMAT_VERSION,
            });
        }
        let d = file.standardiser.mean.len();
        if file.centres.iter().any(|c| c.len() != d)
            || file.weights.iter().any(|w| w.len() != file.bias.len())
        {
            return Err(RbfError::InvalidData(
                "a centre or weight row has the wrong length".into(),
            ));
        }
        let centres = file.centres.concat();
        let weights = file.weights.concat();
        Self::from_parts(
            file.standardiser,
            centres,
            file.widths,
            weights,
            file.bias,
            file.output,
        )?
        .with_names(file.input_names, file.output_names)
    }

    /// The model as JSON. Floats are written in shortest round-trip form, so loading gives
    /// back bit-identical parameters.
    pub fn to_json(&self) -> Result<String> {
        Ok(serde_json::to_string_pretty(&self.to_file())?)
    }

    /// Reads a model from JSON.
    pub fn from_json(json: &str) -> Result<Self> {
        // Read the version first so an old or newer file gets a version error, not a
        // confusing message about a missing field.
        #[derive(Deserialize)]
        struct Header {
            format_version: u32,
        }
        let header: Header = serde_json::from_str(json)?;
        if header.format_version != FORMAT_VERSION {
            return Err(RbfError::FormatVersion {
                found: header.format_version,
                supported: FORMAT_VERSION,
            });
        }
        Self::from_file(serde_json::from_str(json)?)
    }

    /// Writes the model as JSON to `path`.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        std::fs::write(path, self.to_json()?)?;
        Ok(())
    }

    /// Reads a model saved by [`save`](Self::save).
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        Self::from_json(&std::fs::read_to_string(path)?)
    }
}

fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    let mut d2 = 0.0;
    for (x, y) in a.iter().zip(b) {
        let t = x - y;
        d2 += t * t;
    }
    d2
}

/// The logistic function, written to stay finite for large |a|.
pub(crate) fn logistic(a: f64) -> f64 {
    if a >= 0.0 {
        1.0 / (1.0 + (-a).exp())
    } else {
        let e = a.exp();
        e / (1.0 + e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> RbfNetwork {
        RbfNetwork::from_parts(
            Standardiser::identity(2),
            vec![0.0, 0.0, 1.0, 1.0],
            Widths::Shared(0.5),
            vec![1.0, -1.0],
            vec![0.25],
            OutputKind::Linear,
        )
        .unwrap()
    }

    #[test]
    fn prediction_follows_equation_six() {
        let net = tiny();
        let y = net.predict_one(&[0.0, 0.0]).unwrap()[0];
        let expected = 0.25 + 1.0 - (-2.0f64 / (2.0 * 0.25)).exp();
        assert!((y - expected).abs() < 1e-15, "{y} vs {expected}");
    }

    #[test]
    fn prediction_uses_the_training_activations_bit_for_bit() {
        // Identity output weights make the outputs the activations themselves; 40 centres
        // span two prediction chunks.
        let (m, d) = (40, 3);
        let centres: Vec<f64> = (0..m * d)
            .map(|i| ((i * 37) % 11) as f64 * 0.1 - 0.5)
            .collect();
        let widths = Widths::PerCentre((0..m).map(|k| 0.3 + 0.01 * k as f64).collect());
        let weights = (0..m * m)
            .map(|i| if i / m == i % m { 1.0 } else { 0.0 })
            .collect();
        let standardiser = Standardiser {
            mean: vec![0.1, -0.2, 0.3],
            scale: vec![2.0, 0.5, 1.5],
        };
        let net = RbfNetwork::from_parts(
            standardiser,
            centres,
            widths,
            weights,
            vec![0.0; m],
            OutputKind::Linear,
        )
        .unwrap();
        let x = [0.2, -0.4, 0.9];
        let (mut z, mut h) = (vec![0.0; d], vec![0.0; m]);
        net.hidden_raw(&x, &mut z, &mut h);
        assert_eq!(net.predict_one(&x).unwrap(), h);
    }

    #[test]
    fn wrong_input_dimension_is_an_error() {
        assert!(matches!(
            tiny().predict_one(&[0.0, 0.0, 0.0]),
            Err(RbfError::InputDimension {
                expected: 2,
                found: 3
            })
        ));
    }

    #[test]
    fn other_format_versions_are_refused() {
        let json = tiny()
            .to_json()
            .unwrap()
            .replace("\"format_version\": 1", "\"format_version\": 99");
        assert!(matches!(
            RbfNetwork::from_json(&json),
            Err(RbfError::FormatVersion { found: 99, .. })
        ));
    }

    #[test]
    fn logistic_is_stable_far_out() {
        assert_eq!(logistic(-1000.0), 0.0);
        assert_eq!(logistic(1000.0), 1.0);
        assert!((logistic(0.0) - 0.5).abs() < 1e-16);
    }
}
