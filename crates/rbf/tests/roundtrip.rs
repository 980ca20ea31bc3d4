//! Property tests: any valid network written as JSON loads back equal, parameters and
//! names bit for bit, and predicts exactly as the saved one.

use hymas_rbf::{OutputKind, RbfNetwork, Standardiser, Widths};
use proptest::prelude::*;

fn finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |v| v.is_finite())
}

fn positive() -> impl Strategy<Value = f64> {
    finite()
        .prop_map(f64::abs)
        .prop_filter("positive", |v| *v > 0.0)
}

/// A network of 1 to 3 inputs, 1 to 4 centres and 1 to 2 outputs with any finite values.
fn network() -> impl Strategy<Value = RbfNetwork> {
    (
        1..4usize,
        1..5usize,
        1..3usize,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_flat_map(|(d, m, k, shared, logistic)| {
            let widths = if shared {
                positive().prop_map(Widths::Shared).boxed()
            } else {
                prop::collection::vec(positive(), m)
                    .prop_map(Widths::PerCentre)
                    .boxed()
            };
            (
                prop::collection::vec(finite(), d),
                prop::collection::vec(positive(), d),
                prop::collection::vec(finite(), m * d),
                widths,
                prop::collection::vec(finite(), m * k),
                prop::collection::vec(finite(), k),
                prop::collection::vec("\\PC{0,8}", d),
                prop::collection::vec("\\PC{0,8}", k),
            )
                .prop_map(
                    move |(mean, scale, centres, widths, weights, bias, inputs, outputs)| {
                        let output = if logistic {
                            OutputKind::Logistic
                        } else {
                            OutputKind::Linear
                        };
                        let net = RbfNetwork::from_parts(
                            Standardiser { mean, scale },
                            centres,
                            widths,
                            weights,
                            bias,
                            output,
                        )
                        .unwrap();
                        // Names must be unique to be kept; unnamed when they are not.
                        net.clone().with_names(inputs, outputs).unwrap_or(net)
                    },
                )
        })
}

proptest! {
    #[test]
    fn a_network_loads_back_from_its_json(net in network(), x in prop::collection::vec(-10.0..10.0f64, 3)) {
        let json = net.to_json().unwrap();
        let back = RbfNetwork::from_json(&json).unwrap();
        prop_assert_eq!(format!("{back:?}"), format!("{net:?}"));
        let x = &x[..net.n_inputs()];
        let (a, b) = (net.predict_one(x), back.predict_one(x));
        match (a, b) {
            (Ok(a), Ok(b)) => {
                let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
                prop_assert_eq!(bits(&a), bits(&b));
            }
            (a, b) => prop_assert_eq!(a.is_err(), b.is_err()),
        }
    }

    #[test]
    fn a_model_cut_short_is_refused(net in network(), cut in any::<prop::sample::Index>()) {
        let json = net.to_json().unwrap();
        let mut at = cut.index(json.len());
        while !json.is_char_boundary(at) {
            at -= 1;
        }
        prop_assert!(RbfNetwork::from_json(&json[..at]).is_err());
    }
}
