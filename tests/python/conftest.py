from gridfuse_fixtures import cli, root, run_cli  # noqa: F401  (pytest fixtures)
