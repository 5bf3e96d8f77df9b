fn main() -> std::process::ExitCode {
    mfnp_shared::runtime::process_main("perception", |args, shutdown| {
        mfnp_perception::run(&args.config, shutdown).map_err(Into::into)
    })
}
