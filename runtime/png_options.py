"""How the plots' PNG files are written: zlib's fastest level.

A run's plots are written once and looked at, and the file's compression lies on the run's
critical path: for the flagship's `behaviours.png` (1260 × 1476 pixels) zlib's level 1 took
59–61 ms against 95–117 ms at Pillow's default level 6, for a file of 562 KB instead of
514 KB (three encodings each, one process). PNG is lossless: the pixels are the same.
"""

PNG = {"compress_level": 1}
"""The `pil_kwargs` of every `savefig` and `imsave` of a run's plots."""
