fn main() -> std::process::ExitCode {
    mfnp_shared::runtime::process_main("recorder", |args, shutdown| {
        mfnp_recorder::run(&args.config, shutdown)
            .map(|_| ())
            .map_err(Into::into)
    })
}
