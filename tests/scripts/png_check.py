# PNG check of the ParaView test: each picture must differ from the background colour (or from a
# reference picture of the same size) on at least a given fraction of its pixels.
"""/usr/bin/python3 png_check.py MIN_PERCENT [--against REF.png [--on-drawn]] PICTURE.png...

A pixel differs when one of its channels differs by more than 0.1 (of full scale), so that
anti-aliasing and PNG rounding do not count. Without --against, the background colour is the
picture's top-left pixel (no scene draws there: the view is fitted to the data with a margin).
--on-drawn counts only the pixels where REF.png shows something (differs from its top-left
pixel): what the picture adds on top of REF's drawing (the walls over the particles).
Prints the share of each picture; exit code 1 when one is below MIN_PERCENT, 2 on bad input.
"""

import argparse
import sys

import matplotlib.image
import numpy as np

CHANNEL_TOLERANCE = 0.1


def rgb(path):
    image = matplotlib.image.imread(path)  # PNG: floats in [0, 1], H x W x 3 or 4
    if image.ndim != 3 or image.shape[2] < 3:
        raise ValueError(f"{path}: not an RGB picture (shape {image.shape})")
    return image[:, :, :3].astype(np.float64)


def differing(image, reference):
    """Mask of the pixels of image that differ from reference (a picture or a colour)."""
    return np.abs(image - reference).max(axis=2) > CHANNEL_TOLERANCE


def main():
    parser = argparse.ArgumentParser(prog="png_check.py")
    parser.add_argument("min_percent", type=float)
    parser.add_argument("--against", metavar="REF.png")
    parser.add_argument("--on-drawn", action="store_true")
    parser.add_argument("pictures", nargs="+")
    args = parser.parse_args()
    try:
        reference = rgb(args.against) if args.against else None
        if args.on_drawn and reference is None:
            raise ValueError("--on-drawn needs --against")
        failed = False
        for path in args.pictures:
            image = rgb(path)
            if reference is not None and reference.shape != image.shape:
                raise ValueError(f"{path} is {image.shape[:2]}, {args.against} "
                                 f"{reference.shape[:2]}")
            base = reference if reference is not None else image[0, 0]
            differs = differing(image, base)
            what = f"from {args.against}" if reference is not None else "from the background"
            if args.on_drawn:
                differs &= differing(reference, reference[0, 0])
                what += " where it is drawn"
            share = 100.0 * np.count_nonzero(differs) / differs.size
            verdict = "ok" if share >= args.min_percent else "FAIL"
            print(f"{verdict}: {path}: {share:.2f} % of the pixels differ {what} "
                  f"(at least {args.min_percent} % needed)")
            failed |= share < args.min_percent
    except (OSError, ValueError) as e:
        print(f"png_check.py: error: {e}", file=sys.stderr)
        return 2
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
