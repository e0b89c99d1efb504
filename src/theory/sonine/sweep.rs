//! One Sonine point of a sweep from cached pieces (derivations/sonine.md §9): the host's table and
//! solution when the host stays fixed, the pair's table when it stays fixed (a size sweep at fixed
//! mass, eq. 3.12), or the pair's table symbolic in the mass ratio (§9.1, eq. 9.10) when the mass
//! changes, and the impurity solved by the reduced route (eqs. 9.6-9.8). Same outcome as
//! [`super::sonine_hcs`] per point (tests/sonine_fast.rs, tests/sonine_mass_symbolic.rs).

use super::contracted::HostContracted;
use super::engine::{Level, MomentTable};
use super::host::{host_table, sonine_host_with_table, SonineHostState};
use super::impurity::{impurity_table, SonineHcs, SonineImpurityState};
use super::impurity_fast::sonine_impurity_contracted;
use super::mass_symbolic::MassSymbolicTable;
use crate::model::ImpurityProblem;

/// What a sweep keeps between its points.
#[derive(Debug, Clone)]
pub struct SweepCache {
    level: Level,
    /// The sweep's first point.
    base: ImpurityProblem,
    /// The host's solution, with the problem it belongs to.
    host: Option<(ImpurityProblem, SonineHostState)>,
    /// The pair's table when the sweep leaves it unchanged (any diameters, eq. 3.12).
    pair: Option<MomentTable>,
    /// The pair's table symbolic in the mass ratio (eq. 3.12 and §9.1).
    mass_symbolic: Option<MassSymbolicTable>,
    /// The pair's table contracted with the cached host (eq. 9.4), when both are fixed: a point
    /// then only rescales it to its diameters (eq. 3.12).
    contracted: Option<HostContracted>,
}

impl SweepCache {
    /// Cache for a sweep from `base`: the host (table and solution) if `host_fixed`, the pair's
    /// table if `pair_fixed`, else, if `mass_varies`, the mass-symbolic table (which is derived
    /// only if its check of eq. 9.11 passes; otherwise every point derives its own).
    pub fn new(
        base: &ImpurityProblem,
        level: Level,
        host_fixed: bool,
        pair_fixed: bool,
        mass_varies: bool,
    ) -> Self {
        let host = host_fixed.then(|| {
            let t = host_table(base);
            (*base, sonine_host_with_table(base, &t, level))
        });
        let pair = pair_fixed.then(|| impurity_table(base));
        let mass_symbolic = (!pair_fixed && mass_varies)
            .then(|| MassSymbolicTable::derive(&base.impurity, &base.host, &base.pair12))
            .flatten();
        let contracted = match (&host, &pair) {
            (Some((_, h)), Some(t)) => h.hcs().map(|h| HostContracted::new(t, h, level)),
            _ => None,
        };
        SweepCache {
            level,
            base: *base,
            host,
            pair,
            mass_symbolic,
            contracted,
        }
    }

    /// The Sonine host and impurity at `p` (a point of the sweep; pieces that do not belong to
    /// `p` are not used).
    pub fn point(&self, p: &ImpurityProblem) -> SonineHcs {
        let owned;
        // the pair's table serves every diameter (eq. 3.12), not another mass, kappa or pair
        let (b, q) = (&self.base.impurity, &p.impurity);
        let same_pair = b.mass / self.base.host.mass == q.mass / p.host.mass
            && b.kappa == q.kappa
            && self.base.host.kappa == p.host.kappa
            && self.base.pair12 == p.pair12;
        let same_host =
            matches!(&self.host, Some((b, _)) if b.host == p.host && b.pair22 == p.pair22);
        if let (true, true, Some(ct), Some((_, h))) =
            (same_host, same_pair, &self.contracted, &self.host)
        {
            let ct = ct.for_sizes(p.impurity.sigma, p.host.sigma, 1.0);
            return SonineHcs {
                level: self.level,
                host: *h,
                impurity: sonine_impurity_contracted(p, &ct, None),
            };
        }
        let host = match &self.host {
            Some((_, h)) if same_host => *h,
            _ => {
                owned = host_table(p);
                sonine_host_with_table(p, &owned, self.level)
            }
        };
        let impurity = match host.hcs() {
            Some(h) => {
                let table = match (&self.pair, &self.mass_symbolic) {
                    (Some(t), _) if same_pair => t.for_sizes(p.impurity.sigma, p.host.sigma, 1.0),
                    (_, Some(s)) if s.serves(&p.impurity, &p.host, &p.pair12) => {
                        s.table_for(&p.impurity, &p.host, 1.0)
                    }
                    _ => impurity_table(p),
                };
                let ct = HostContracted::new(&table, h, self.level);
                sonine_impurity_contracted(p, &ct, None)
            }
            None => SonineImpurityState::NoHostHcs,
        };
        SonineHcs {
            level: self.level,
            host,
            impurity,
        }
    }
}
