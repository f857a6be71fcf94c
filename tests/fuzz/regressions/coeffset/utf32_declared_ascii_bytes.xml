<?xml version="1.0" encoding="UTF-32"?>
<coefficientSet vehicle="X" version="1"> at </coefficientSet>
