# adit_cli: filled in by its layer's work
