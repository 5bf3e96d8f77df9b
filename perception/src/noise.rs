//! Seeded segmentation noise on top of ground-truth labels: missed instances, false positives
//! (e.g. a "tv_monitor" on a picture frame) and confusions between similar classes. Decisions are
//! per (frame, instance), so a whole object is missed or confused at once, as a detector would.

use mfnp_shared::category as cat;
use mfnp_shared::config::SegmentationNoise;

pub struct NoiseModel {
    cfg: SegmentationNoise,
}

/// Similar classes a detector confuses.
fn confusion_of(id: u8) -> Option<u8> {
    Some(match id {
        cat::SOFA => cat::CHAIR,
        cat::CHAIR => cat::SOFA,
        cat::BED => cat::SOFA,
        cat::TABLE => cat::DESK,
        cat::DESK => cat::TABLE,
        cat::SINK => cat::TOILET,
        cat::CABINET => cat::REFRIGERATOR,
        _ => return None,
    })
}

fn hash(a: u64, b: u64) -> u64 {
    let mut x = a ^ b.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    x ^= x >> 33;
    x = x.wrapping_mul(0xff51_afd7_ed55_8ccd);
    x ^= x >> 33;
    x = x.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    x ^ (x >> 33)
}

fn unit(h: u64) -> f32 {
    (h >> 40) as f32 / (1u64 << 24) as f32
}

impl NoiseModel {
    pub fn new(cfg: &SegmentationNoise) -> Self {
        Self { cfg: cfg.clone() }
    }

    /// What happens to instance `inst` in frame `seq`: 0 nothing, 1 missed, 2 confused,
    /// 3 false positive (a picture read as a tv_monitor).
    fn action(&self, seq: u64, inst: u16) -> u8 {
        let r = unit(hash(self.cfg.seed ^ seq, inst as u64));
        let c = &self.cfg;
        if r < c.miss_rate {
            1
        } else if r < c.miss_rate + c.confusion_rate {
            2
        } else if r < c.miss_rate + c.confusion_rate + c.false_positive_rate {
            3
        } else {
            0
        }
    }

    /// Applies the noise for frame `seq` in place. Changed pixels get a lower confidence.
    /// Only object pixels with an instance id are touched; the decision is a pure function of
    /// (seed, frame, instance), made once per run of equal instance ids.
    pub fn apply(
        &mut self,
        seq: u64,
        instance: &[u16],
        category: &mut [u8],
        confidence: &mut [u8],
    ) {
        if !self.cfg.enabled {
            return;
        }
        let n = category.len().min(instance.len()).min(confidence.len());
        let mut i = 0;
        while i < n {
            let inst = instance[i];
            let run = instance[i..n]
                .iter()
                .position(|&x| x != inst)
                .unwrap_or(n - i);
            let (cats, confs) = (&mut category[i..i + run], &mut confidence[i..i + run]);
            i += run;
            if inst == 0 {
                continue;
            }
            let action = self.action(seq, inst);
            if action == 0 {
                continue;
            }
            for (c, q) in cats.iter_mut().zip(confs.iter_mut()) {
                if cat::object_index(*c).is_none() {
                    continue;
                }
                match action {
                    1 => {
                        *c = cat::VOID;
                        *q = 0;
                    }
                    2 => {
                        if let Some(to) = confusion_of(*c) {
                            *c = to;
                            *q = 180;
                        }
                    }
                    _ if *c == cat::PICTURE => {
                        *c = cat::TV_MONITOR;
                        *q = 200;
                    }
                    _ => {}
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The per-pixel form the run-based `apply` must equal.
    fn reference(cfg: &SegmentationNoise, seq: u64, inst: &[u16], cat_: &mut [u8], q: &mut [u8]) {
        let m = NoiseModel::new(cfg);
        for i in 0..cat_.len() {
            if inst[i] == 0 || cat::object_index(cat_[i]).is_none() {
                continue;
            }
            match m.action(seq, inst[i]) {
                1 => (cat_[i], q[i]) = (cat::VOID, 0),
                2 => {
                    if let Some(c) = confusion_of(cat_[i]) {
                        (cat_[i], q[i]) = (c, 180);
                    }
                }
                3 if cat_[i] == cat::PICTURE => (cat_[i], q[i]) = (cat::TV_MONITOR, 200),
                _ => {}
            }
        }
    }

    #[test]
    fn run_based_apply_equals_the_per_pixel_rule() {
        let cfg = SegmentationNoise {
            enabled: true,
            miss_rate: 0.25,
            confusion_rate: 0.25,
            false_positive_rate: 0.25,
            ..SegmentationNoise::default()
        };
        let mut x = 12345u64;
        let mut next = || {
            x = hash(x, 1);
            x
        };
        let n = 5000;
        // runs of instances (some 0), categories mixing structure and objects within a run
        let mut inst = vec![0u16; n];
        let mut cats = vec![0u8; n];
        let mut i = 0;
        while i < n {
            let len = (next() % 40 + 1) as usize;
            let id = (next() % 30) as u16;
            for k in i..(i + len).min(n) {
                inst[k] = id;
                cats[k] = (next() % cat::NUM_IDS as u64) as u8;
            }
            i += len;
        }
        for seq in 0..20 {
            let (mut a, mut qa) = (cats.clone(), vec![255u8; n]);
            let (mut b, mut qb) = (cats.clone(), vec![255u8; n]);
            NoiseModel::new(&cfg).apply(seq, &inst, &mut a, &mut qa);
            reference(&cfg, seq, &inst, &mut b, &mut qb);
            assert_eq!((a, qa), (b, qb), "frame {seq}");
        }
    }
}
