# adit_import: filled in by its layer's work
