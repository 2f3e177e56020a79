from microrheology.cli import main

raise SystemExit(main())
