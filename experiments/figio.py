"""Shared by the plot scripts: deterministic, atomic figure files."""
import os

import matplotlib.pyplot as plt


def save(fig, out, name, exts=("png",), dpi=110):
    """Writes OUT/NAME.<ext> for each ext atomically (temporary file, then rename), without the
    dates and software versions matplotlib would embed, so reruns give the same bytes."""
    for ext in exts:
        final = os.path.join(out, f"{name}.{ext}")
        tmp = final + f".tmp.{os.getpid()}.{ext}"
        meta = {"Software": None} if ext == "png" else {"Creator": None, "Producer": None,
                                                        "CreationDate": None}
        fig.savefig(tmp, dpi=dpi, metadata=meta)
        os.replace(tmp, final)
    plt.close(fig)
