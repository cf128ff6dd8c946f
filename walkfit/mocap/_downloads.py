"""Downloads into walkfit's cache folder, through pooch, with errors that say what went wrong.

pooch (the library behind ``scipy.datasets``) does the work: it streams the file to a temporary
name beside its destination, checks its sha256 when one is known, moves it into place only then,
keeps a good copy already there, and retries after a failed attempt (waiting 1 s, then 2 s, ...).
walkfit adds what pooch leaves to its callers:

* the cache folder (:func:`default_cache_dir`);
* a progress callback ``progress(bytes_done, bytes_total_or_None)``
  (:class:`walkfit._progress.CallbackProgressBar` adapts it to pooch);
* failures that no retry can mend (HTTP 404, no network) raised at once, without waiting;
* a :class:`~walkfit.errors.DownloadError` for every failure, naming the URL and what went
  wrong, instead of an exception of requests or pooch;
* an optional check of the file's first bytes, e.g. to refuse an HTML error page that a server
  sends with status 200.

What is specific to CMU's site (trial ids, the ASF/AMC pairing) is in
:mod:`walkfit.mocap._cmu`; the sample clips of the tests are in :mod:`walkfit.mocap._samples`.
"""
from __future__ import annotations

import contextlib
import errno
import logging
import os
import re
import socket
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from walkfit import __version__
from walkfit._progress import CallbackProgressBar, ProgressCallback
from walkfit._validation import check_callable, check_instance, check_integer, check_positive, set_fields
from walkfit.errors import DownloadError, InputError

#: The User-Agent of walkfit's requests.
USER_AGENT = f"walkfit/{__version__} (teaching app; pooch)"

#: Bytes read from the server at a time (and between two progress reports).
CHUNK_BYTES = 64 * 1024

#: Default seconds to wait for the connection and for each read.
DEFAULT_TIMEOUT = 10.0

#: Default further attempts after a failed one (pooch's ``retry_if_failed``).
DEFAULT_RETRIES = 2

_OFFLINE_ERRNOS = {errno.ENETUNREACH, errno.EHOSTUNREACH, errno.ENETDOWN, errno.EHOSTDOWN}

#: ``check(first_bytes) -> None or reason``: refuses a downloaded file that is not what was asked for.
ContentCheck = Callable[[bytes], "str | None"]


def default_cache_dir() -> Path:
    """walkfit's cache folder: ``$WALKFIT_CACHE_DIR``, else ``$XDG_CACHE_HOME/walkfit``, else
    ``~/.cache/walkfit``. Not created here."""
    env = os.environ.get("WALKFIT_CACHE_DIR")
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        return Path(xdg).expanduser() / "walkfit"
    return Path.home() / ".cache" / "walkfit"


def check_url(url, name: str = "url") -> str:
    """An http:// or https:// URL, without a trailing slash.

    Examples
    --------
    >>> check_url("http://mocap.cs.cmu.edu/subjects/", "base_url")
    'http://mocap.cs.cmu.edu/subjects'
    >>> check_url("ftp://example.org", "base_url")
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: base_url = 'ftp://example.org' must be an http:// or https:// URL
    """
    if not isinstance(url, str) or not re.match(r"https?://[^/]", url):
        raise InputError(f"{name} = {url!r} must be an http:// or https:// URL")
    return url.rstrip("/")


@dataclass(frozen=True)
class DownloadOptions:
    """The options every download takes, validated when made.

    Parameters
    ----------
    timeout : float, default 10
        Seconds to wait for the connection and for each read, > 0.
    retries : int, default 2
        Further attempts after a timeout, a dropped connection, an HTTP 5xx answer or a checksum
        mismatch, >= 0 (pooch waits 1 s before the first, 2 s before the second, ...).
    progress : callable, optional
        ``progress(bytes_done, bytes_total_or_None)`` while a file downloads.

    Examples
    --------
    >>> DownloadOptions(timeout=5).timeout
    5.0
    >>> DownloadOptions(retries=-1)
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: retries = -1 is outside [0, inf)
    """

    timeout: float = DEFAULT_TIMEOUT
    retries: int = DEFAULT_RETRIES
    progress: ProgressCallback | None = None

    def __post_init__(self):
        set_fields(self, timeout=check_positive(self.timeout, "timeout", "s"),
                   retries=check_integer(self.retries, "retries", min_val=0),
                   progress=check_callable(self.progress, "progress", allow_none=True))


def download_file(url: str, dest, *, sha256: str | None = None, timeout: float = DEFAULT_TIMEOUT,
                  retries: int = DEFAULT_RETRIES, progress: ProgressCallback | None = None,
                  check: ContentCheck | None = None) -> Path:
    """Fetch `url` into the file `dest`, unless a good copy is there already.

    A file at `dest` is kept when `sha256` is None or matches it; otherwise it is fetched again.
    The download goes to a temporary file beside `dest` and replaces it only when complete and
    matching `sha256` (pooch), and passing `check`; so `dest` never holds a partial file.

    Parameters
    ----------
    url : str
        An http:// or https:// URL.
    dest : str or Path
        The file to write; its folder is created when missing.
    sha256 : str, optional
        The expected hex digest of the whole file.
    timeout, retries, progress
        As :class:`DownloadOptions` (default 10 s, 2 retries, no progress callback).
    check : callable, optional
        ``check(first_bytes) -> None or reason``: a reason refuses the file (it is removed).

    Returns
    -------
    Path
        `dest`.

    Raises
    ------
    DownloadError
        Naming `url` and what happened: no network, timeout, dropped connection, HTTP error,
        checksum mismatch, or the reason `check` gave.
    """
    fetch_file(url, dest, sha256=sha256, options=DownloadOptions(timeout, retries, progress),
               check=check)
    return Path(dest)


def fetch_file(url: str, dest, *, sha256=None, options: DownloadOptions | None = None, check=None,
               offset: int = 0, missing: str = "no such file on the server") -> bool:
    """:func:`download_file`, telling whether it downloaded; ``options`` the timeout, retries and
    progress callback (default ``DownloadOptions()``).

    `offset` is added to both numbers the progress callback gets (files fetched before this one
    in the same download); `missing` explains an HTTP 404 in the error message.

    Returns
    -------
    bool
        True when the file was downloaded, False when a good copy was kept.
    """
    import pooch
    import requests

    url = check_url(url)
    options = check_instance(options, "options", DownloadOptions) if options is not None \
        else DownloadOptions()
    timeout, retries, progress = options.timeout, options.retries, options.progress
    if sha256 is not None and not (isinstance(sha256, str) and re.fullmatch(r"[0-9a-fA-F]{64}", sha256)):
        raise InputError(f"sha256 = {sha256!r} must be 64 hex digits")
    dest = Path(dest)
    bar = None if progress is None else CallbackProgressBar(progress, offset)
    known = None if sha256 is None else sha256.lower()
    fetcher = pooch.create(path=dest.parent, base_url="", registry={dest.name: known},
                           urls={dest.name: url}, retry_if_failed=retries)
    checked = _CheckContent(url, check)
    try:
        with _pooch_silent():
            fetcher.fetch(dest.name, downloader=_Downloader(timeout, bar, missing), processor=checked)
    except requests.RequestException as exc:
        raise DownloadError(f"download of {url} failed after {retries + 1} attempt(s): "
                            f"{_describe(exc, timeout)}") from exc
    except ValueError as exc:          # pooch: the sha256 of the download does not match
        raise DownloadError(f"download of {url} failed after {retries + 1} attempt(s): "
                            f"{_checksum_text(exc, known)}; the file was removed") from exc
    except OSError as exc:
        raise DownloadError(f"cannot write {dest}: {exc.strerror or exc}") from exc
    return checked.downloaded


@contextlib.contextmanager
def _pooch_silent():
    """pooch's own log lines ("Downloading file ... to ...") off: walkfit's callers report a
    download through the progress callback, and a ``--quiet`` command must print nothing."""
    import pooch

    logger = pooch.get_logger()
    level = logger.level
    logger.setLevel(logging.WARNING)
    try:
        yield
    finally:
        logger.setLevel(level)


class _Downloader:
    """pooch's HTTP downloader with walkfit's timeout, User-Agent and progress.

    pooch retries whatever raises an exception of requests (or a ValueError); failures that no
    retry can mend are raised here as a DownloadError, which pooch passes on at once.
    """

    def __init__(self, timeout: float, bar: CallbackProgressBar | None, missing: str):
        import pooch

        self.bar = bar
        self.missing = missing
        self.http = pooch.HTTPDownloader(progressbar=bar if bar is not None else False,
                                         chunk_size=CHUNK_BYTES, timeout=timeout,
                                         headers={"User-Agent": USER_AGENT})

    def __call__(self, url, output_file, pooch_instance):
        import requests

        if self.bar is not None:
            self.bar.restart()
        try:
            self.http(url, output_file, pooch_instance)
        except requests.HTTPError as exc:
            status = exc.response.status_code
            if status >= 500 or status == 429:
                raise                     # the server may recover: pooch retries
            text = _http_text(exc.response)
            if status == 404:
                text += f" ({self.missing})"
            raise DownloadError(f"download of {url} failed: {text}") from exc
        except requests.ConnectionError as exc:
            reason = None if isinstance(exc, requests.Timeout) else _offline_reason(exc)
            if reason is not None:
                raise DownloadError(f"cannot reach {url}: {reason}. Are you offline? Without a "
                                    "network, put clips in a local folder ($WALKFIT_MOCAP_DIR) "
                                    "instead") from exc
            raise
        if self.bar is not None:
            self.bar.finish(os.path.getsize(output_file))


class _CheckContent:
    """pooch processor: runs `check` on a file just downloaded and records that it was."""

    def __init__(self, url: str, check: ContentCheck | None):
        self.url = url
        self.check = check
        self.downloaded = False

    def __call__(self, fname, action, pooch_instance):
        if action == "fetch":             # a good copy was there already
            return fname
        self.downloaded = True
        if self.check is not None:
            with open(fname, "rb") as handle:
                reason = self.check(handle.read(4096))
            if reason is not None:
                os.remove(fname)
                raise DownloadError(f"download of {self.url} failed: {reason}; the file was removed")
        return fname


def _http_text(response) -> str:
    return f"HTTP {response.status_code} {response.reason}"


def _checksum_text(exc: ValueError, known: str | None) -> str:
    """pooch's checksum message, short: both digests when pooch's text gives them."""
    found = re.search(r"expected (\S+) but got ([0-9a-fA-F]+)", str(exc))
    if found is None:
        return f"checksum mismatch ({exc})"
    return f"checksum mismatch (sha256 {found.group(2)}, expected {known or found.group(1)})"


def _causes(exc: BaseException):
    """`exc` and the exceptions it wraps (requests -> urllib3 -> socket), outermost first."""
    seen, stack = set(), [exc]
    while stack:
        err = stack.pop()
        if err is None or id(err) in seen:
            continue
        seen.add(id(err))
        yield err
        stack.extend([getattr(err, "reason", None), err.__cause__, err.__context__,
                      *(a for a in err.args if isinstance(a, BaseException))])


def _offline_reason(exc: BaseException) -> str | None:
    """Why the server cannot be reached at all (refused, unknown host, no route), else None."""
    for err in _causes(exc):
        if type(err).__name__ == "NameResolutionError" or isinstance(err, socket.gaierror):
            return "the host name cannot be resolved"
        if isinstance(err, ConnectionRefusedError):
            return "connection refused"
        if isinstance(err, OSError) and err.errno in _OFFLINE_ERRNOS:
            return os.strerror(err.errno).lower()
    return None


def _describe(exc: BaseException, timeout: float) -> str:
    """What a failure of requests means, in a few words."""
    import requests

    if isinstance(exc, requests.Timeout):
        return f"timed out after {timeout:g} s waiting for the server"
    if isinstance(exc, requests.HTTPError):
        return _http_text(exc.response)
    last = list(_causes(exc))[-1]
    cause = str(last) if str(last).startswith(type(last).__name__) else f"{type(last).__name__}: {last}"
    if isinstance(exc, requests.exceptions.ChunkedEncodingError):
        return f"the connection dropped before the end of the file ({cause})"
    return f"the connection failed ({cause})"
