//! A Levenberg-Marquardt solver for argmin (Marquardt's diagonal scaling), on nalgebra vectors.
//!
//! argmin 0.11 ships Gauss-Newton but no Levenberg-Marquardt; this implements argmin's
//! [`Solver`] trait so that the resection runs through argmin's `Executor` (iteration limits,
//! termination reasons) with a damped step that cannot diverge from a poor starting pose.
//! Each iteration solves `(J^T J + lambda diag(J^T J)) delta = -J^T r`, accepts the step when
//! the sum of squares drops (then `lambda /= 3`) and otherwise raises `lambda` by 4 and retries.
//! A step whose residuals cannot be evaluated (a point moved behind the camera) is rejected
//! like an uphill one.

use argmin::core::{
    Error, IterState, Jacobian, KV, Operator, Problem, Solver, State, TerminationReason,
    TerminationStatus,
};
use nalgebra::{DMatrix, DVector};

/// argmin state used by [`LevenbergMarquardt`].
pub type LmState = IterState<DVector<f64>, (), DMatrix<f64>, (), DVector<f64>, f64>;

/// Levenberg-Marquardt with Marquardt's scaling.
#[derive(Debug, Clone)]
pub struct LevenbergMarquardt {
    lambda: f64,
    /// Stop when the step is below this fraction of the parameter norm (plus an absolute 1e-12).
    pub step_tol: f64,
    /// Stop when the relative decrease of the sum of squares is below this.
    pub cost_tol: f64,
    converged: bool,
}

impl Default for LevenbergMarquardt {
    fn default() -> Self {
        Self {
            lambda: 1e-3,
            step_tol: 1e-12,
            cost_tol: 1e-14,
            converged: false,
        }
    }
}

fn sse(r: &DVector<f64>) -> f64 {
    r.norm_squared()
}

impl<O> Solver<O, LmState> for LevenbergMarquardt
where
    O: Operator<Param = DVector<f64>, Output = DVector<f64>>
        + Jacobian<Param = DVector<f64>, Jacobian = DMatrix<f64>>,
{
    fn name(&self) -> &str {
        "Levenberg-Marquardt"
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: LmState,
    ) -> Result<(LmState, Option<KV>), Error> {
        let p = state
            .take_param()
            .ok_or_else(|| argmin::core::ArgminError::NotInitialized {
                text: "Levenberg-Marquardt needs an initial parameter vector".into(),
            })?;
        let r = problem.apply(&p)?;
        let c = sse(&r);
        Ok((state.param(p).residuals(r).cost(c), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: LmState,
    ) -> Result<(LmState, Option<KV>), Error> {
        let p =
            state
                .get_param()
                .cloned()
                .ok_or_else(|| argmin::core::ArgminError::PotentialBug {
                    text: "Levenberg-Marquardt: param not set".into(),
                })?;
        let r = state.get_residuals().cloned().ok_or_else(|| {
            argmin::core::ArgminError::PotentialBug {
                text: "Levenberg-Marquardt: residuals not set".into(),
            }
        })?;
        let cost = sse(&r);
        let j = problem.jacobian(&p)?;
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        let n = p.len();
        let dmax = jtj.diagonal().amax().max(1e-300);
        for _ in 0..30 {
            let mut a = jtj.clone();
            for k in 0..n {
                a[(k, k)] += self.lambda * jtj[(k, k)].max(1e-12 * dmax);
            }
            let Some(chol) = a.cholesky() else {
                self.lambda *= 4.0;
                continue;
            };
            let delta = -chol.solve(&g);
            // Predicted decrease of the Gauss-Newton model ||r + J delta||^2: when even that
            // is at rounding level, the minimum is reached (saves the futile damping retries).
            let pred = -(2.0 * g.dot(&delta) + (&j * &delta).norm_squared());
            if pred <= 1e-13 * cost {
                self.converged = true;
                return Ok((state.param(p).residuals(r).cost(cost), None));
            }
            let trial = &p + &delta;
            let accepted = match problem.apply(&trial) {
                Ok(rt) => {
                    let ct = sse(&rt);
                    if ct.is_finite() && ct <= cost {
                        let small_step = delta.norm() <= self.step_tol * (p.norm() + 1e-12);
                        let small_cost = cost - ct <= self.cost_tol * cost.max(1e-300);
                        self.converged = small_step || small_cost;
                        self.lambda = (self.lambda / 3.0).max(1e-12);
                        Some((trial, rt, ct))
                    } else {
                        None
                    }
                }
                Err(_) => None,
            };
            if let Some((pt, rt, ct)) = accepted {
                return Ok((state.param(pt).residuals(rt).cost(ct), None));
            }
            self.lambda *= 4.0;
            if self.lambda > 1e16 {
                break;
            }
        }
        // No downhill step at any damping: a (local) minimum to working precision.
        self.converged = true;
        Ok((state.param(p).residuals(r).cost(cost), None))
    }

    fn terminate(&mut self, _state: &LmState) -> TerminationStatus {
        if self.converged {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}
