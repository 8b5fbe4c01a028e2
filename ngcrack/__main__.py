"""``python -m ngcrack run ...``, the same as the ``ngcrack`` console script."""

from .cli.main import console

if __name__ == "__main__":
    console()
