//! The bodies' schedules: `[[drive]]` and a `[[revolute]]`'s `steer`, each row refused at its
//! place (not finite, or its time not 0 first and then increasing).

use nalgebra::Vector2;

use super::Checker;
use crate::bodies::{Body, Drive, Steering};
use crate::scenario::ScenarioError;
use crate::scenario::schema::{At, RawDrive, RawRevolute};

impl Checker<'_> {
    /// A schedule's rows, each finite, the first at t = 0 and the times increasing.
    fn schedule<const N: usize>(
        &self,
        rows: &At<Vec<At<[f64; N]>>>,
        field: &str,
    ) -> Result<Vec<[f64; N]>, ScenarioError> {
        let list = rows.get_ref();
        if list.is_empty() {
            return Err(self.error(rows.span(), field, "a schedule needs at least one row"));
        }
        for (k, row) in list.iter().enumerate() {
            let (r, place) = (row.get_ref(), format!("{field}[{k}]"));
            if r.iter().any(|x| !x.is_finite()) {
                return Err(self.error(row.span(), &place, "every entry must be finite"));
            }
            if r.iter().any(|&x| !super::in_range(x)) {
                return Err(self.error(row.span(), &place, super::TOO_LARGE));
            }
            if k == 0 && r[0] != 0.0 {
                let message = format!("the first row's time must be 0, got {}", r[0]);
                return Err(self.error(row.span(), &place, message));
            }
            let before = k.checked_sub(1).map(|j| list[j].get_ref()[0]);
            if let Some(t) = before.filter(|&t| r[0] <= t) {
                let message = format!(
                    "times must increase from row to row: {} does not follow {t}",
                    r[0]
                );
                return Err(self.error(row.span(), &place, message));
            }
        }
        Ok(list.iter().map(|r| *r.get_ref()).collect())
    }

    /// The `k`-th `[[drive]]` (from 0) on one of `bodies`.
    pub(super) fn drive(
        &self,
        d: &RawDrive,
        k: usize,
        bodies: &[Body],
    ) -> Result<Drive, ScenarioError> {
        let field = |key: &str| format!("drive[{k}].{key}");
        let body = self.body_named(&d.body, &field("body"), bodies)?;
        if bodies[body].fixed {
            let message = format!(
                "`{}` is fixed: a drive needs a body that moves",
                bodies[body].name
            );
            return Err(self.error(d.body.span(), &field("body"), message));
        }
        let point = match &d.point {
            Some(p) => self.pair(p, &field("point"))?,
            None => Vector2::zeros(),
        };
        Ok(Drive {
            body,
            point,
            schedule: self.schedule(&d.schedule, &field("schedule"))?,
        })
    }

    /// The steering of the `k`-th `[[revolute]]`, if it has a `steer`.
    pub(super) fn steering(
        &self,
        r: &RawRevolute,
        k: usize,
    ) -> Result<Option<Steering>, ScenarioError> {
        let Some(steer) = &r.steer else {
            return Ok(None);
        };
        Ok(Some(Steering {
            revolute: k,
            schedule: self.schedule(steer, &format!("revolute[{k}].steer"))?,
        }))
    }
}
