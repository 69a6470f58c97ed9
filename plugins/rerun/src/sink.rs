//! Where a recording goes ([`RecordingSink`]), the errors of opening and closing it
//! ([`RecordError`]), and the atomic `.rrd` file protocol: data is written to a temporary name in
//! the target folder and renamed to its final name only when [`Recording::finish`] succeeds, so an
//! interrupted or failed run never leaves a half-written `recording.rrd`.

use std::path::{Path, PathBuf};

use re_sdk::{RecordingStream, RecordingStreamBuilder};

use crate::rrd_file::{RrdFileSink, WriterStatus};

/// The version of the Rerun SDK this crate links; a viewer must have the same version.
pub const RERUN_VERSION: &str = "0.36.3";

/// The default port of a Rerun viewer's gRPC proxy.
pub const DEFAULT_VIEWER_PORT: u16 = 9876;

/// Where a recording is sent.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RecordingSink {
    /// Save an `.rrd` file at this path (written to a temporary name, renamed at the end),
    /// uncompressed: faster to write, larger (see `rrd_file`).
    File(PathBuf),
    /// As [`RecordingSink::File`], lz4-compressed as the Rerun SDK writes files: smaller, slower.
    CompressedFile(PathBuf),
    /// Spawn a Rerun viewer (the `rerun` binary on `PATH`) and stream to it.
    Spawn,
    /// Stream to a running viewer at this address: `HOST:PORT` (e.g. `127.0.0.1:9876`) or a full
    /// `rerun+http://HOST:PORT/proxy` URL.
    Connect(String),
    /// Record nothing.
    None,
}

impl RecordingSink {
    /// The sink chosen by the CLI flags `--no-recording`, `--connect ADDR` and `--spawn`
    /// (in that order of precedence; the CLI makes them mutually exclusive), else a file at
    /// `default_file` (e.g. `out/<scene>/recording.rrd`).
    pub fn from_flags(
        no_recording: bool,
        spawn: bool,
        connect: Option<String>,
        default_file: PathBuf,
    ) -> RecordingSink {
        if no_recording {
            RecordingSink::None
        } else if let Some(addr) = connect {
            RecordingSink::Connect(addr)
        } else if spawn {
            RecordingSink::Spawn
        } else {
            RecordingSink::File(default_file)
        }
    }

    /// This sink, with a file sink compressed when `compress` (other sinks unchanged).
    pub fn compressed(self, compress: bool) -> RecordingSink {
        match self {
            RecordingSink::File(path) if compress => RecordingSink::CompressedFile(path),
            other => other,
        }
    }
}

/// Errors of opening, writing and closing a recording. Each message names the path or address
/// and says what to do.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The folder of a file sink cannot be created or written.
    #[error(
        "cannot write the recording to {}: the folder {} is not writable ({source}); \
         choose another output folder with --out, or turn recording off with --no-recording",
        path.display(), dir.display()
    )]
    NotWritable {
        /// The recording file asked for.
        path: PathBuf,
        /// Its folder.
        dir: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A file sink path that is a folder or has no file name.
    #[error(
        "the recording path {} is not a file path; give a path ending in a file name such as recording.rrd",
        .0.display()
    )]
    NotAFile(PathBuf),
    /// `--spawn` without a `rerun` binary on `PATH`.
    #[error(
        "--spawn needs the Rerun viewer, but no `rerun` executable is on PATH; install the matching \
         version with `pip install rerun-sdk=={version}` (or `cargo install rerun-cli --version {version} --locked`), \
         or save a file instead and open it later with `rerun out/<scene>/recording.rrd`",
        version = RERUN_VERSION
    )]
    ViewerNotInstalled,
    /// The `--connect` address is not a Rerun gRPC proxy address.
    #[error(
        "cannot connect to a Rerun viewer at '{addr}': {message}; give HOST:PORT (e.g. 127.0.0.1:{DEFAULT_VIEWER_PORT}) \
         or rerun+http://HOST:PORT/proxy"
    )]
    BadAddress {
        /// The address given.
        addr: String,
        /// What is wrong with it.
        message: String,
    },
    /// The Rerun SDK refused to open the sink.
    #[error("cannot open the Rerun recording ({what}): {source}")]
    Open {
        /// Which sink.
        what: String,
        /// The SDK's error.
        source: Box<re_sdk::RecordingStreamError>,
    },
    /// Pending data could not be flushed to the sink.
    #[error("cannot flush the Rerun recording to {what}: {message}")]
    Flush {
        /// Which sink.
        what: String,
        /// The SDK's error text.
        message: String,
    },
    /// The finished temporary file could not be renamed to its final name.
    #[error("cannot move the finished recording {} to {}: {source}", from.display(), to.display())]
    Rename {
        /// The temporary file.
        from: PathBuf,
        /// The final path.
        to: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The finished temporary file is missing or empty: the SDK's writer failed.
    #[error(
        "the Rerun writer produced no data in {}; check free disk space and permissions of the folder",
        .0.display()
    )]
    EmptyFile(PathBuf),
    /// A timeline value that is not a finite number.
    #[error(
        "cannot put {what} = {value} on a recording timeline: the value is not finite or is out of range"
    )]
    NotFinite {
        /// What the value is.
        what: String,
        /// The value.
        value: f64,
    },
    /// A swept coordinate that the model does not have.
    #[error(
        "cannot sweep coordinate '{0}': the model has no coordinate of that name (see `paleomech inspect`)"
    )]
    UnknownCoordinate(String),
    /// The SDK refused to log an entity.
    #[error("cannot log {entity} to the recording: {message}")]
    Log {
        /// The entity path.
        entity: String,
        /// The SDK's error text.
        message: String,
    },
}

/// A file sink's temporary and final names, and its writer's status.
#[derive(Debug, Clone)]
struct PendingFile {
    temporary: PathBuf,
    target: PathBuf,
    writer: WriterStatus,
}

/// An open recording: the Rerun stream and, for a file sink, the pending file.
///
/// Dropping a `Recording` without [`Recording::finish`] closes the stream and deletes the
/// temporary file, so no partial recording is left behind.
#[derive(Debug)]
pub struct Recording {
    stream: RecordingStream,
    pending: Option<PendingFile>,
    description: String,
}

impl Recording {
    /// Opens `sink` for an application named `app_id` (shown by the viewer). Checks everything
    /// that can be checked up front: a file sink's folder is created if missing and must be
    /// writable; `Spawn` needs `rerun` on `PATH`; `Connect` needs a valid address. Returns
    /// `Ok(None)` for [`RecordingSink::None`].
    pub fn open(sink: &RecordingSink, app_id: &str) -> Result<Option<Recording>, RecordError> {
        let app = re_sdk::ApplicationId::try_new(app_id).map_err(|e| RecordError::Log {
            entity: format!("application id '{app_id}'"),
            message: format!("{e}; give a non-empty application id"),
        })?;
        let builder = || RecordingStreamBuilder::new(app.clone()).send_properties(false);
        let open_err = |what: &str| {
            let what = what.to_string();
            move |source| RecordError::Open {
                what: what.clone(),
                source: Box::new(source),
            }
        };
        let (stream, pending, description) = match sink {
            RecordingSink::None => return Ok(None),
            RecordingSink::File(path) | RecordingSink::CompressedFile(path) => {
                let compress = matches!(sink, RecordingSink::CompressedFile(_));
                let mut pending = prepare_file(path)?;
                let what = format!("file {}", path.display());
                let (sink, status) =
                    RrdFileSink::create(&pending.temporary, compress).map_err(|message| {
                        let _ = std::fs::remove_file(&pending.temporary);
                        RecordError::Flush {
                            what: what.clone(),
                            message,
                        }
                    })?;
                pending.writer = status;
                let stream = builder().buffered().map_err(open_err(&what))?;
                stream.set_sink(Box::new(sink));
                (stream, Some(pending), what)
            }
            RecordingSink::Spawn => {
                if find_on_path("rerun").is_none() {
                    return Err(RecordError::ViewerNotInstalled);
                }
                let stream = builder().spawn().map_err(open_err("spawned viewer"))?;
                (stream, None, "a spawned Rerun viewer".to_string())
            }
            RecordingSink::Connect(addr) => {
                let url = viewer_url(addr)?;
                let what = format!("viewer at {url}");
                let stream = builder().connect_grpc_opts(url).map_err(|e| match e {
                    re_sdk::RecordingStreamError::UriError(_)
                    | re_sdk::RecordingStreamError::NotAProxyEndpoint => RecordError::BadAddress {
                        addr: addr.clone(),
                        message: e.to_string(),
                    },
                    other => open_err(&what)(other),
                })?;
                (stream, None, what)
            }
        };
        // Reproducible recordings: no wall-clock timeline.
        stream.set_log_time_enabled(false);
        Ok(Some(Recording {
            stream,
            pending,
            description,
        }))
    }

    /// The Rerun stream (cheap to clone; all clones feed the same sink).
    pub fn stream(&self) -> &RecordingStream {
        &self.stream
    }

    /// Where the recording goes, in words (for messages).
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The final path of a file sink (`None` for viewers).
    pub fn target(&self) -> Option<&Path> {
        self.pending.as_ref().map(|p| p.target.as_path())
    }

    /// Flushes everything, closes the sink and, for a file sink, renames the temporary file to
    /// its final name. Returns the final path of a file sink.
    pub fn finish(mut self) -> Result<Option<PathBuf>, RecordError> {
        let flushed = self.stream.flush_blocking();
        // Dropping the file sink runs its writer to completion (footer included).
        self.stream.disconnect();
        let pending = self.pending.take();
        let flushed = flushed
            .map_err(|e| e.to_string())
            .and_then(|()| pending.as_ref().map_or(Ok(()), |p| p.writer.result()));
        if let Err(e) = flushed {
            if let Some(p) = &pending {
                let _ = std::fs::remove_file(&p.temporary);
            }
            return Err(RecordError::Flush {
                what: self.description.clone(),
                message: e,
            });
        }
        let Some(p) = pending else {
            return Ok(None);
        };
        let size = std::fs::metadata(&p.temporary)
            .map(|m| m.len())
            .unwrap_or(0);
        if size == 0 {
            let _ = std::fs::remove_file(&p.temporary);
            return Err(RecordError::EmptyFile(p.temporary));
        }
        std::fs::rename(&p.temporary, &p.target).map_err(|source| {
            let _ = std::fs::remove_file(&p.temporary);
            RecordError::Rename {
                from: p.temporary.clone(),
                to: p.target.clone(),
                source,
            }
        })?;
        Ok(Some(p.target))
    }
}

impl Drop for Recording {
    fn drop(&mut self) {
        if let Some(p) = self.pending.take() {
            self.stream.disconnect();
            let _ = std::fs::remove_file(&p.temporary);
        }
    }
}

/// Creates the folder of `path` if needed and proves it writable by creating and removing a
/// probe file; returns the temporary and final names.
fn prepare_file(path: &Path) -> Result<PendingFile, RecordError> {
    let Some(name) = path.file_name() else {
        return Err(RecordError::NotAFile(path.to_path_buf()));
    };
    if path.is_dir() {
        return Err(RecordError::NotAFile(path.to_path_buf()));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let not_writable = |source| RecordError::NotWritable {
        path: path.to_path_buf(),
        dir: dir.clone(),
        source,
    };
    std::fs::create_dir_all(&dir).map_err(not_writable)?;
    let temporary = dir.join(format!(
        ".{}.{}.partial",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&temporary, b"").map_err(not_writable)?;
    std::fs::remove_file(&temporary).map_err(not_writable)?;
    Ok(PendingFile {
        temporary,
        target: path.to_path_buf(),
        writer: WriterStatus::default(),
    })
}

/// The gRPC proxy URL of a viewer address: `HOST:PORT` → `rerun+http://HOST:PORT/proxy`; a URL
/// with a scheme is kept as given.
pub fn viewer_url(addr: &str) -> Result<String, RecordError> {
    let addr = addr.trim();
    if addr.is_empty() {
        return Err(RecordError::BadAddress {
            addr: addr.to_string(),
            message: "the address is empty".into(),
        });
    }
    if addr.contains("://") {
        return Ok(addr.to_string());
    }
    let with_port = if addr
        .rsplit_once(':')
        .is_some_and(|(_, p)| p.parse::<u16>().is_ok())
    {
        addr.to_string()
    } else if addr.contains(':') {
        return Err(RecordError::BadAddress {
            addr: addr.to_string(),
            message: "the port is not a number from 0 to 65535".into(),
        });
    } else {
        format!("{addr}:{DEFAULT_VIEWER_PORT}")
    };
    Ok(format!("rerun+http://{with_port}/proxy"))
}

/// The first executable file named `name` in a folder of `PATH`.
pub fn find_on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| is_executable(p))
}

#[cfg(unix)]
fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(p).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_executable(p: &Path) -> bool {
    p.is_file() || p.with_extension("exe").is_file()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viewer_addresses_become_proxy_urls() {
        assert_eq!(
            viewer_url("127.0.0.1:9877").unwrap(),
            "rerun+http://127.0.0.1:9877/proxy"
        );
        assert_eq!(
            viewer_url("localhost").unwrap(),
            "rerun+http://localhost:9876/proxy"
        );
        assert_eq!(
            viewer_url("rerun+http://h:1/proxy").unwrap(),
            "rerun+http://h:1/proxy"
        );
        assert!(matches!(
            viewer_url("host:99999"),
            Err(RecordError::BadAddress { .. })
        ));
        assert!(matches!(
            viewer_url(" "),
            Err(RecordError::BadAddress { .. })
        ));
    }

    #[test]
    fn a_folder_is_not_a_recording_path() {
        let dir = std::env::temp_dir();
        assert!(matches!(prepare_file(&dir), Err(RecordError::NotAFile(_))));
    }
}
