"""The DMP method as pure numpy functions (thesis chapter 2, appendix A)."""
