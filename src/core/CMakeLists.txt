# adit_core: filled in by its layer's work
