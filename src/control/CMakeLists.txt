# adit_control: filled in by its layer's work
