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

    /// Applies the noise for frame `seq` in place. Changed pixels get a lower confidence.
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
        let seed = self.cfg.seed;
        // One decision per instance and frame, cached for the run of equal ids that dominates.
        let (mut last, mut action) = (u16::MAX, 0u8);
        for i in 0..category.len() {
            let inst = instance[i];
            if inst == 0 || cat::object_index(category[i]).is_none() {
                continue;
            }
            if inst != last {
                last = inst;
                let r = unit(hash(seed ^ seq, inst as u64));
                action = if r < self.cfg.miss_rate {
                    1
                } else if r < self.cfg.miss_rate + self.cfg.confusion_rate {
                    2
                } else if r < self.cfg.miss_rate
                    + self.cfg.confusion_rate
                    + self.cfg.false_positive_rate
                {
                    3
                } else {
                    0
                };
            }
            match action {
                1 => {
                    category[i] = cat::VOID;
                    confidence[i] = 0;
                }
                2 => {
                    if let Some(c) = confusion_of(category[i]) {
                        category[i] = c;
                        confidence[i] = 180;
                    }
                }
                3 if category[i] == cat::PICTURE => {
                    category[i] = cat::TV_MONITOR;
                    confidence[i] = 200;
                }
                _ => {}
            }
        }
    }
}
