//! Faults on the emulator's outgoing datagrams: loss, duplication, corruption, reordering.
//! Seeded, so a soak run can be replayed.

use std::net::{SocketAddr, UdpSocket};

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Faults {
    pub loss: f32,
    pub duplicate: f32,
    pub corrupt: f32,
    /// Probability that a datagram is held back and sent after the next one.
    pub reorder: f32,
    pub seed: u64,
}

fn unit(seed: u64, tick: u64, salt: u64) -> f32 {
    let mut x =
        seed ^ tick.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ salt.wrapping_mul(0xD6E8_FEB8_6659_FD93);
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 29;
    (x >> 40) as f32 / (1u64 << 24) as f32
}

#[derive(Default)]
pub struct Outbox {
    held: Option<Vec<u8>>,
}

impl Outbox {
    /// Sends `bytes` (possibly altered) and returns how many datagrams went out.
    pub fn send(
        &mut self,
        sock: &UdpSocket,
        to: SocketAddr,
        bytes: &[u8],
        f: &Faults,
        tick: u64,
    ) -> u64 {
        let mut sent = 0;
        let mut emit = |b: &[u8]| {
            if sock.send_to(b, to).is_ok() {
                sent += 1;
            }
        };
        if unit(f.seed, tick, 1) < f.loss {
            return 0;
        }
        let mut data = bytes.to_vec();
        if unit(f.seed, tick, 2) < f.corrupt {
            let i = (unit(f.seed, tick, 3) * data.len() as f32) as usize % data.len();
            data[i] ^= 0x5A;
        }
        if self.held.is_none() && unit(f.seed, tick, 4) < f.reorder {
            self.held = Some(data);
            return 0;
        }
        emit(&data);
        if let Some(h) = self.held.take() {
            emit(&h);
        }
        if unit(f.seed, tick, 5) < f.duplicate {
            emit(&data);
        }
        sent
    }
}
