fn main() -> std::process::ExitCode {
    mfnp_shared::runtime::process_main_with_flags("go1-driver", |args, shutdown| {
        let opts = mfnp_go1_driver::process::Options::from_args(&args.config, &args.rest)?;
        mfnp_go1_driver::process::run(&args.config, opts, shutdown).map_err(Into::into)
    })
}
