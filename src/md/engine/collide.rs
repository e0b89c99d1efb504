//! Carrying out a predicted collision with the one collision rule (derivations/md.md §2, eq. 2.3)
//! and the collapse guard (eq. 5.5).

use super::{pair_index, Engine};
use crate::collision::Vec3;

impl Engine {
    /// Minimum-image separation from `i` to `j` at the current time.
    #[inline]
    pub fn separation(&self, i: usize, j: usize) -> Vec3 {
        let mut dr = self.position(j) - self.position(i);
        for d in 0..3 {
            dr[d] -= self.l * (dr[d] / self.l).round();
        }
        dr
    }

    /// Separation from `i` to `j` computed exactly as the cell scan of `i` computes it (same
    /// image shift from the cell coordinates, same operation order), so the approach test here
    /// and in the prediction agree bit for bit; both particles must be at the current time.
    #[inline]
    pub(super) fn contact_separation(&self, i: usize, j: usize) -> Vec3 {
        let (ci, cj) = (self.slot[i].cc, self.slot[j].cc);
        let mut shift = Vec3::zeros();
        for d in 0..3 {
            let diff = cj[d] as i64 - ci[d] as i64;
            if diff > 1 {
                shift[d] = -self.l;
            } else if diff < -1 {
                shift[d] = self.l;
            }
        }
        self.p[j].r + shift - self.p[i].r
    }

    /// Apply the one collision rule to the touching pair (i, j) (eq. 2.3).
    pub(super) fn collide(&mut self, i: usize, j: usize) {
        self.drift(i);
        self.drift(j);
        let dr = self.contact_separation(i, j);
        let (si, sj) = (self.p[i].species(), self.p[j].species());
        let (mut vi, mut vj) = (self.p[i].v, self.p[j].v);
        let (mut wi, mut wj) = (self.omega[i], self.omega[j]);
        if dr.dot(&(vj - vi)) >= 0.0 {
            // receding at contact (a grazing prediction whose sign flipped by round-off since it
            // was made): nothing happens; the caller re-predicts both with the same arithmetic
            self.counts.grazing += 1;
            return;
        }
        let sigma_hat = dr / dr.norm();
        self.rules[si as usize][sj as usize]
            .collide(&sigma_hat, &mut vi, &mut wi, &mut vj, &mut wj);
        self.p[i].v = vi;
        self.p[j].v = vj;
        self.omega[i] = wi;
        self.omega[j] = wj;
        self.p[i].bump();
        self.p[j].bump();
        self.counts.collisions[pair_index(si, sj)] += 1;
        if si != sj {
            self.counts.host_feedback += 1;
        }
        // collapse guard (eq. 5.5): a particle taking part in many collisions in a row, each
        // within gap_eps of its previous one (same partner or alternating partners)
        for (a, b) in [(i, j), (j, i)] {
            if self.t - self.last_t[a] < self.gap_eps {
                self.streak[a] += 1;
                if self.streak[a] >= self.streak_limit && self.collapse.is_none() {
                    self.collapse = Some(format!(
                        "inelastic collapse: particle {a} (last partner {b}) had {} collisions in a row with time gaps below {:.1e} (collapse-gap {} mean free times)",
                        self.streak[a], self.gap_eps, self.gap_mft
                    ));
                }
            } else {
                self.streak[a] = 0;
            }
            self.last_partner[a] = b as u32;
            self.last_t[a] = self.t;
        }
    }
}

/// Collisions in a row, each within the collapse gap of the one before, after which a tracer
/// passes through the host it meets (md.md eq. 9.6).
pub(crate) const SQUEEZE_STREAK: u32 = 20;

impl Engine {
    /// A tracer event (md.md §9, eq. 9.1): impurity `i` meets host `j`; the impurity takes its
    /// half of the one two-sided rule (the rule is applied to copies of the host's velocity and
    /// spin, which are then dropped, so the impurity's outcome equals the two-sided one bit for
    /// bit) and the host is not touched at all: not drifted, not counted, not re-predicted.
    pub(super) fn collide_tracer(&mut self, i: usize, j: usize) {
        self.drift(i);
        let pj = self.p[j];
        let rj = pj.r + pj.v * (self.t - pj.t);
        let (ci, cj) = (self.slot[i].cc, self.slot[j].cc);
        let mut shift = Vec3::zeros();
        for d in 0..3 {
            let diff = cj[d] as i64 - ci[d] as i64;
            if diff > 1 {
                shift[d] = -self.l;
            } else if diff < -1 {
                shift[d] = self.l;
            }
        }
        let dr = rj + shift - self.p[i].r;
        let (si, sj) = (self.p[i].species(), pj.species());
        let (mut vi, mut wi) = (self.p[i].v, self.omega[i]);
        if dr.dot(&(pj.v - vi)) >= 0.0 {
            self.counts.grazing += 1;
            return;
        }
        // a squeeze (md.md eq. 9.6): two hosts closing on the tracer, which hosts do not feel,
        // trap it in an inelastic collapse with geometrically shrinking gaps; once
        // SQUEEZE_STREAK such collisions have come in a row the tracer passes through the host
        // it meets (as through any host it overlaps, eq. 9.3) until the gaps open again
        let quick = self.t - self.last_t[i] < self.gap_eps;
        if quick && self.streak[i] + 1 >= SQUEEZE_STREAK {
            self.streak[i] += 1;
            self.counts.squeezed += 1;
            // pass-throughs that never open the gaps again are a failure, not physics
            if self.streak[i] >= self.streak_limit.max(2 * SQUEEZE_STREAK)
                && self.collapse.is_none()
            {
                self.collapse = Some(format!(
                    "tracer squeeze not resolved: impurity {i} (last host {j}) had {} events in a row with time gaps below {:.1e} (collapse-gap {} mean free times), passing through from the {SQUEEZE_STREAK}th on",
                    self.streak[i], self.gap_eps, self.gap_mft
                ));
            }
            self.last_partner[i] = j as u32;
            self.last_t[i] = self.t;
            self.p[i].bump();
            return;
        }
        let (mut vj, mut wj) = (pj.v, self.omega[j]);
        let sigma_hat = dr / dr.norm();
        self.rules[si as usize][sj as usize]
            .collide(&sigma_hat, &mut vi, &mut wi, &mut vj, &mut wj);
        self.p[i].v = vi;
        self.omega[i] = wi;
        self.p[i].bump();
        self.counts.collisions[pair_index(si, sj)] += 1;
        if quick {
            self.streak[i] += 1;
        } else {
            self.streak[i] = 0;
        }
        self.last_partner[i] = j as u32;
        self.last_t[i] = self.t;
    }
}
