//! Adam (Kingma & Ba), the step rule of both gradient trainers.

/// Adam with the usual constants, for full-batch deterministic descent.
pub(crate) struct Adam {
    rate: f64,
    first: Vec<f64>,
    second: Vec<f64>,
    t: i32,
}

impl Adam {
    /// A fresh optimiser for `n` parameters with step size `rate`.
    pub(crate) fn new(n: usize, rate: f64) -> Self {
        Self {
            rate,
            first: vec![0.0; n],
            second: vec![0.0; n],
            t: 0,
        }
    }

    /// One step of `params` against the gradient `grad`.
    pub(crate) fn step(&mut self, params: &mut [f64], grad: &[f64]) {
        const B1: f64 = 0.9;
        const B2: f64 = 0.999;
        self.t += 1;
        let (c1, c2) = (1.0 - B1.powi(self.t), 1.0 - B2.powi(self.t));
        for (((p, g), m), v) in params
            .iter_mut()
            .zip(grad)
            .zip(&mut self.first)
            .zip(&mut self.second)
        {
            *m = B1 * *m + (1.0 - B1) * g;
            *v = B2 * *v + (1.0 - B2) * g * g;
            *p -= self.rate * (*m / c1) / ((*v / c2).sqrt() + 1e-8);
        }
    }
}
