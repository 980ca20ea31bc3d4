//! The numeric inputs: roles problems, RBF training data and saved RBF models.

use hymas_rbf::{Dataset, Fit, HybridParams, ParamGuard, RbfNetwork};
use hymas_roles::ProblemFile;

/// `hymas roles solve --input FILE`: [`ProblemFile::from_json`]. An accepted problem is
/// solved (an error is fine, a panic is not) and its report written as JSON.
pub fn roles_problem(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = ProblemFile::from_json(text) else {
        return;
    };
    if let Ok(report) = file.solve() {
        let _ = serde_json::to_string(&report);
        let _ = report.to_string();
    }
}

/// `hymas rbf fit --data FILE` and `predict`: [`hymas_cli::read_columns_from`], asked for
/// every column of the file's header but the last as inputs and the last as the output.
/// What it accepts is finite and small enough to train on: fitting a small network to it
/// may fail for want of rows or spread, never for a value that overflowed.
pub fn rbf_csv(data: &[u8]) {
    let Some(header) = data.split(|b| *b == b'\n').next() else {
        return;
    };
    let Ok(header) = std::str::from_utf8(header) else {
        return;
    };
    let mut names: Vec<String> = header.split(',').map(|n| n.trim().to_owned()).collect();
    let Some(output) = names.pop() else {
        return;
    };
    let outputs = vec![output];
    let Ok((columns, rows)) = hymas_cli::read_columns_from(data, "fuzz.csv", &[&names, &outputs])
    else {
        return;
    };
    let [inputs, targets]: [Vec<f64>; 2] = columns.try_into().expect("two column groups");
    assert_eq!(inputs.len(), rows * names.len());
    assert_eq!(targets.len(), rows);
    for v in inputs.iter().chain(&targets) {
        assert!(
            v.is_finite() && v.abs() <= hymas_cli::MAX_CELL_MAGNITUDE,
            "accepted {v}"
        );
    }
    let Ok(dataset) = Dataset::new(names.len(), 1, inputs, targets) else {
        return;
    };
    let Ok(trainer) = HybridParams::new(rows.min(3)).check() else {
        return;
    };
    match trainer.fit(&dataset) {
        Ok(net) => {
            let _ = net.predict_dataset(&dataset);
        }
        Err(error) => {
            let message = error.to_string();
            assert!(
                !message.contains("finite"),
                "accepted data that overflows in training: {message}"
            );
        }
    }
}

/// `hymas rbf predict --model FILE`: [`RbfNetwork::from_json`]. An accepted model writes
/// back as JSON that loads equal, and predicts (an error is fine, a panic is not).
pub fn rbf_model(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(net) = RbfNetwork::from_json(text) else {
        return;
    };
    let json = net.to_json().expect("an accepted model writes as JSON");
    let again = RbfNetwork::from_json(&json)
        .unwrap_or_else(|e| panic!("the written model is refused: {e}\n{json}"));
    assert_eq!(net, again, "the model changed on the way back");
    let x = vec![0.5; net.n_inputs()];
    let _ = net.predict_one(&x);
    let _ = net.predict(&[]);
}
