fn main() -> std::process::ExitCode {
    mfnp_shared::runtime::process_main("decider", |args, shutdown| {
        mfnp_decider::process::run(&args.config, shutdown).map_err(Into::into)
    })
}
