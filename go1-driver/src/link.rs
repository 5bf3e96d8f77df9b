//! The UDP link to the robot. Only datagrams from the configured robot address are accepted;
//! short, long, bad-CRC and foreign datagrams are dropped and counted, never a panic.

use std::net::{SocketAddr, UdpSocket};

use crate::protocol::{high_state, CrcForm, DecodeError};

#[derive(Debug, Default, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct LinkStats {
    pub sent: u64,
    pub send_errors: u64,
    pub accepted: u64,
    pub plain_crc: u64,
    pub encrypted_crc: u64,
    pub dropped_foreign: u64,
    pub dropped_short: u64,
    pub dropped_long: u64,
    pub dropped_bad_head: u64,
    pub dropped_bad_crc: u64,
}

pub struct Link {
    socket: UdpSocket,
    robot: SocketAddr,
    buf: Box<[u8; 2048]>,
    pub stats: LinkStats,
}

impl Link {
    pub fn open(bind: SocketAddr, robot: SocketAddr) -> std::io::Result<Self> {
        let socket = UdpSocket::bind(bind)?;
        socket.set_nonblocking(true)?;
        Ok(Self {
            socket,
            robot,
            buf: Box::new([0; 2048]),
            stats: LinkStats::default(),
        })
    }

    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    pub fn send(&mut self, datagram: &[u8]) {
        match self.socket.send_to(datagram, self.robot) {
            Ok(_) => self.stats.sent += 1,
            // A robot that is not there yet gives ECONNREFUSED on loopback; keep sending.
            Err(_) => self.stats.send_errors += 1,
        }
    }

    /// Reads every queued datagram and returns the newest valid state.
    pub fn receive_newest(&mut self) -> Option<high_state::HighState> {
        let mut newest = None;
        loop {
            let (n, from) = match self.socket.recv_from(&mut self.buf[..]) {
                Ok(r) => r,
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => break,
                Err(_) => continue,
            };
            if from != self.robot {
                self.stats.dropped_foreign += 1;
                continue;
            }
            match high_state::HighState::decode(&self.buf[..n]) {
                Ok(d) => {
                    self.stats.accepted += 1;
                    match d.crc_form {
                        CrcForm::Plain => self.stats.plain_crc += 1,
                        CrcForm::Encrypted => self.stats.encrypted_crc += 1,
                    }
                    newest = Some(d.msg);
                }
                Err(DecodeError::Short { .. }) => self.stats.dropped_short += 1,
                Err(DecodeError::Long { .. }) => self.stats.dropped_long += 1,
                Err(DecodeError::BadHead(_)) => self.stats.dropped_bad_head += 1,
                Err(DecodeError::BadCrc { .. }) => self.stats.dropped_bad_crc += 1,
            }
        }
        newest
    }
}
