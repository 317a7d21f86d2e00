# adit_mission: filled in by its layer's work
