# Tests of tools/ (subcommands run in-process or as the built binary).
