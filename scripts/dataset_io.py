"""Reading make_dataset's files (src/learning/dataset_file.cpp): <prefix>.bin holds the columns back
to back (little-endian float32, the episode id as int32), <prefix>.json the sidecar with each
column's name, dtype and byte offset, the sample count and the SHA-256 of the .bin. numpy only: the
training, the Table 1 runs and report and the excitation analysis all read through here."""
from __future__ import annotations

import hashlib
import json
import pathlib
from typing import Any

import numpy as np

DTYPES = {"float32": "<f4", "int32": "<i4"}


def read_dataset(sidecar: pathlib.Path, names=None, check_hash: bool = False) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """({name: column}, sidecar) of the dataset whose sidecar is `sidecar`: every column, or those in
    `names`; with `check_hash`, only after checking the format and the .bin against the SHA-256."""
    sidecar = pathlib.Path(sidecar)
    meta = json.loads(sidecar.read_text())
    binary = sidecar.parent / meta["data_file"]
    if check_hash:
        if meta.get("format") != "edwa_dataset":
            raise SystemExit(f"{sidecar}: format = {meta.get('format')!r}: expected 'edwa_dataset'")
        digest = hashlib.sha256()
        with open(binary, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 22), b""):
                digest.update(chunk)
        if digest.hexdigest() != meta["sha256"]:
            raise SystemExit(f"{binary}: SHA-256 {digest.hexdigest()} differs from the sidecar's {meta['sha256']}")
    n = int(meta["samples"])
    columns = {c["name"]: np.fromfile(binary, dtype=DTYPES[c["dtype"]], count=n, offset=int(c["offset_bytes"]))
               for c in meta["columns"] if names is None or c["name"] in names}
    return columns, meta
