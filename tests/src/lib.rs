//! The multi-floor ObjectNav simulator, Go1 emulator, episodes and metrics
