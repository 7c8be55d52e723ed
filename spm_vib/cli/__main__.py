"""``python -m spm_vib.cli``: the spm-vib command line."""

from .app import main

raise SystemExit(main())
