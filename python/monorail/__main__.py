"""``python -m monorail`` runs the command line."""

from monorail.cli import main

raise SystemExit(main())
