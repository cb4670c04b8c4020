//! `ductus edit`: the motor-plan editor in the browser ([`ductus::edit`]), served to this
//! machine only.

use std::io::Write;
use std::net::TcpListener;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result};
use clap::Args;
use ductus::edit::{Editor, serve};

/// `ductus edit`'s arguments.
#[derive(Debug, Args)]
pub(crate) struct EditArgs {
    /// The glyphs: an embedded set (`scripts`, `readability`), a plan file (.json, saved back to
    /// it) or a font or drawing (fitted first; its outlines are drawn under each glyph).
    #[arg(value_name = "SET|PLAN.json|FONT", default_value = "scripts")]
    glyphs: String,
    /// Save to this plan file, atomically (default: the plan file opened; an embedded set or a
    /// font has none, so Save asks for this).
    #[arg(short, long, value_name = "PLAN.json")]
    output: Option<PathBuf>,
    /// Only these characters of a font or drawing (a whole font takes a while to fit).
    #[arg(long, value_name = "CHARS")]
    chars: Option<String>,
    /// Port on 127.0.0.1 (0: a free one).
    #[arg(long, default_value_t = 0)]
    port: u16,
    /// Open the page in the desktop's browser (xdg-open).
    #[arg(long)]
    open: bool,
}

pub(crate) fn run(args: &EditArgs) -> Result<()> {
    let chars: Option<Vec<char>> = args.chars.as_ref().map(|s| s.chars().collect());
    let mut editor = Editor::open(&args.glyphs, chars.as_deref(), args.output.clone())?;
    let listener = TcpListener::bind(("127.0.0.1", args.port))
        .with_context(|| format!("cannot listen on 127.0.0.1 port {}", args.port))?;
    let url = format!("http://127.0.0.1:{}/", listener.local_addr()?.port());
    // Until here Ctrl-C ends the run at once (a font may take long to fit); from the moment the
    // address is printed it stops the server, so a client that reads the address and at once
    // sends SIGINT finds the handler in place.
    let stop = Arc::new(AtomicBool::new(false));
    let raised = Arc::clone(&stop);
    let _ = ctrlc::set_handler(move || raised.store(true, Ordering::Relaxed));
    let mut out = std::io::stdout().lock();
    writeln!(out, "ductus edit: {url} (Ctrl-C to stop)").context("standard output")?;
    out.flush().context("standard output")?;
    drop(out);
    if args.open
        && let Err(e) = std::process::Command::new("xdg-open").arg(&url).spawn()
    {
        note!("warning: cannot open a browser ({e}): open {url} yourself");
    }
    serve(listener, &mut editor, &stop)?;
    Ok(())
}
