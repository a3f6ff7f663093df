//! The Newton solve of the multi-harmonic balance: the start, the regularised friction's
//! continuation, damped Newton and the public residual/Jacobian.

use super::*;

impl MhbSolver {
    /// Solves for the periodic steady state under the road harmonics `road` (length H + 1,
    /// index j = harmonic j, `road[0]` ignored: a constant level moves the car rigidly).
    ///
    /// `initial`: displacement harmonics `X_0..=X_H` to start Newton from (e.g. the previous
    /// pass of a cascade); with friction it is then solved at the final δ directly (falling back
    /// to the continuation if that fails). `None`: start from [`solve_hb1`] for the base
    /// harmonic (scaled to `U_1`) plus the linear response of the higher harmonics.
    ///
    /// Errors: invalid groups or lengths, [`HarmonicError::SingularJacobian`],
    /// [`HarmonicError::NewtonDidNotConverge`].
    pub fn solve(
        &mut self,
        groups: &QuarterCarGroups,
        road: &[Complex64],
        initial: Option<&[Complex64]>,
    ) -> Result<MhbSolution, HarmonicError> {
        groups.validate()?;
        let h = self.config.harmonics;
        check_len("road", road.len(), h + 1)?;
        for u in road {
            if !(u.re.is_finite() && u.im.is_finite()) {
                return Err(invalid("road", u.norm(), "harmonics must be finite"));
            }
        }
        let eta = groups.eta;
        let forcing: Vec<Complex64> = (0..=h)
            .map(|j| {
                if j == 0 {
                    Complex64::new(0.0, 0.0)
                } else {
                    road[j] * (j as f64 * eta).powi(2)
                }
            })
            .collect();
        let scale = forcing.iter().map(|f| f.norm()).fold(1e-300, f64::max);
        let tol = self.config.tolerance * scale;

        let (mut z, warm) = match initial {
            Some(x) => {
                check_len("initial", x.len(), h + 1)?;
                (pack(x), true)
            }
            None => (pack(&self.initial_guess(groups, road)), false),
        };

        let mut stats = NewtonStats {
            iterations: 0,
            continuation_steps: 0,
            residual: f64::INFINITY,
            delta: 0.0,
            exact_friction: false,
        };
        let zb = groups.zeta * groups.beta;
        let exact_law = Law {
            zb,
            r: groups.r,
            delta: 0.0,
            exact: true,
        };
        if groups.r == 0.0 {
            let law = Law {
                zb,
                r: 0.0,
                delta: 1.0,
                exact: false,
            };
            self.newton(groups, &forcing, law, &mut z, tol, &mut stats)?;
        } else {
            let want_exact = self.config.friction == FrictionModel::Exact;
            if want_exact {
                let mut ze = z.clone();
                if self
                    .newton(groups, &forcing, exact_law, &mut ze, tol, &mut stats)
                    .is_ok()
                {
                    z = ze;
                    stats.exact_friction = true;
                }
            }
            if !stats.exact_friction {
                self.solve_regularised(groups, &forcing, zb, &mut z, warm, tol, &mut stats)?;
                if want_exact {
                    // Polish: the regularised solution is often inside the exact basin.
                    let mut ze = z.clone();
                    let mut polish = stats;
                    if self
                        .newton(groups, &forcing, exact_law, &mut ze, tol, &mut polish)
                        .is_ok()
                    {
                        z = ze;
                        stats = polish;
                        stats.exact_friction = true;
                    }
                }
            }
            if stats.exact_friction {
                stats.delta = 0.0;
            }
        }

        let displacement = unpack(&z, h);
        let law = if stats.exact_friction {
            exact_law
        } else {
            Law {
                zb,
                r: groups.r,
                delta: if groups.r == 0.0 { 1.0 } else { stats.delta },
                exact: false,
            }
        };
        self.aft(groups, &displacement, law);
        let force = (0..=h)
            .map(|j| {
                if j == 0 {
                    displacement[0] + self.g_hat[0].re
                } else {
                    displacement[j] * Complex64::new(1.0, j as f64 * eta * groups.beta)
                        + 2.0 * self.g_hat[j]
                }
            })
            .collect();
        Ok(MhbSolution {
            displacement,
            force,
            stats,
        })
    }

    /// The tanh-regularised friction: warm start at the final width, else continuation.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn solve_regularised(
        &mut self,
        groups: &QuarterCarGroups,
        forcing: &[Complex64],
        zb: f64,
        z: &mut DVector<f64>,
        warm: bool,
        tol: f64,
        stats: &mut NewtonStats,
    ) -> Result<(), HarmonicError> {
        let final_rel = self.friction_width();
        let law = |delta| Law {
            zb,
            r: groups.r,
            delta,
            exact: false,
        };
        if warm {
            let mut zw = z.clone();
            let delta = final_rel * self.velocity_scale(groups, &zw);
            if self
                .newton(groups, forcing, law(delta), &mut zw, tol, stats)
                .is_ok()
            {
                *z = zw;
                stats.delta = delta;
                return Ok(());
            }
        }
        let mut rel = self.config.friction_start.max(final_rel);
        // The velocity scale is fixed by the start (hb1, or the frictionless linear response
        // where hb1 sticks), so that δ does not shrink with a creeping x'.
        let v_scale = self.velocity_scale(groups, z);
        loop {
            let delta = rel * v_scale;
            self.newton(groups, forcing, law(delta), z, tol, stats)?;
            stats.delta = delta;
            if rel <= final_rel {
                return Ok(());
            }
            rel = (rel * 0.5).max(final_rel);
        }
    }

    /// Start: hb1 scaled to the base road harmonic, linear response for j ≥ 2 (and for j = 1
    /// when hb1 has no non-stop solution).
    pub(super) fn initial_guess(
        &self,
        groups: &QuarterCarGroups,
        road: &[Complex64],
    ) -> Vec<Complex64> {
        let h = self.config.harmonics;
        let eta = groups.eta;
        let mut x: Vec<Complex64> = (0..=h)
            .map(|j| {
                if j == 0 {
                    return Complex64::new(0.0, 0.0);
                }
                let w = j as f64 * eta;
                let l = Complex64::new(1.0 - w * w, w * groups.beta);
                if l.norm() == 0.0 {
                    Complex64::new(0.0, 0.0)
                } else {
                    road[j] * (w * w) / l
                }
            })
            .collect();
        let amp = road[1].norm();
        if amp > 0.0 {
            if let Ok(s) = solve_hb1(&groups.for_amplitude(amp)) {
                let phase = Complex64::from_polar(1.0, road[1].arg());
                x[1] = s.displacement_harmonic() * amp * phase;
                x[0] = Complex64::new(s.a0 * amp, 0.0);
            }
        }
        x
    }

    /// `max|x'|` over the grid for the packed unknowns (floor 1e-300).
    pub(super) fn velocity_scale(&mut self, groups: &QuarterCarGroups, z: &DVector<f64>) -> f64 {
        let x = unpack(z, self.config.harmonics);
        self.synthesise_velocity(groups.eta, &x);
        self.buf.iter().map(|c| c.re.abs()).fold(1e-300, f64::max)
    }

    /// Damped Newton (backtracking on the max-norm) at a fixed law; updates z and stats.
    pub(super) fn newton(
        &mut self,
        groups: &QuarterCarGroups,
        forcing: &[Complex64],
        law: Law,
        z: &mut DVector<f64>,
        tol: f64,
        stats: &mut NewtonStats,
    ) -> Result<(), HarmonicError> {
        let dim = z.len();
        let mut jac = DMatrix::zeros(dim, dim);
        // The trial's Jacobian, made with its residual (one AFT): an accepted trial's residual
        // and Jacobian are the next iteration's, not made again.
        let mut trial_jac = DMatrix::zeros(dim, dim);
        let mut res = self.residual(groups, forcing, law, z, Some(&mut jac));
        let mut norm = res.amax();
        stats.continuation_steps += 1;
        for it in 0..self.config.max_iterations {
            if norm <= tol {
                stats.residual = norm;
                return Ok(());
            }
            stats.iterations += 1;
            let step = jac
                .clone()
                .lu()
                .solve(&(-&res))
                .ok_or(HarmonicError::SingularJacobian { iteration: it })?;
            let mut lambda = 1.0;
            loop {
                let trial = &*z + &step * lambda;
                let r_trial = self.residual(groups, forcing, law, &trial, Some(&mut trial_jac));
                let n_trial = r_trial.amax();
                if n_trial < norm || lambda < 1e-3 {
                    *z = trial;
                    res = r_trial;
                    norm = n_trial;
                    std::mem::swap(&mut jac, &mut trial_jac);
                    break;
                }
                lambda *= 0.5;
            }
        }
        stats.residual = norm;
        if norm <= tol {
            return Ok(());
        }
        Err(HarmonicError::NewtonDidNotConverge {
            iterations: self.config.max_iterations,
            residual: norm,
            tolerance: tol,
            delta: if law.r == 0.0 { 0.0 } else { law.delta },
        })
    }

    /// The residual vector and the analytic Jacobian at displacement harmonics `x` (length
    /// H + 1) with friction width `Some(δ)` (absolute; ignored when r = 0) or `None` for the
    /// exact friction, in the packed real layout
    /// `(X_0, Re X_1, Im X_1, …)` for both rows and columns. For tests and diagnostics.
    pub fn residual_and_jacobian(
        &mut self,
        groups: &QuarterCarGroups,
        road: &[Complex64],
        x: &[Complex64],
        friction_delta: Option<f64>,
    ) -> Result<(Vec<f64>, DMatrix<f64>), HarmonicError> {
        groups.validate()?;
        let h = self.config.harmonics;
        check_len("road", road.len(), h + 1)?;
        check_len("x", x.len(), h + 1)?;
        let delta = friction_delta.unwrap_or(1.0);
        if groups.r > 0.0 && !(delta.is_finite() && delta > 0.0) {
            return Err(invalid(
                "delta",
                delta,
                "must be finite and > 0 with friction",
            ));
        }
        let forcing: Vec<Complex64> = (0..=h)
            .map(|j| {
                if j == 0 {
                    Complex64::new(0.0, 0.0)
                } else {
                    road[j] * (j as f64 * groups.eta).powi(2)
                }
            })
            .collect();
        let law = Law {
            zb: groups.zeta * groups.beta,
            r: groups.r,
            delta: if groups.r == 0.0 { 1.0 } else { delta },
            exact: friction_delta.is_none(),
        };
        let mut jac = DMatrix::zeros(2 * h + 1, 2 * h + 1);
        let res = self.residual(groups, &forcing, law, &pack(x), Some(&mut jac));
        Ok((res.iter().copied().collect(), jac))
    }
}
