"""The six muscles of the shoulder models (Terrier et al. 2008, Table A1; Terrier et al.
2010, Table 1), named alike in every family and in the order of every table."""

MUSCLES = ("MD", "AD", "PD", "SS", "SC", "IS")
"""The six muscles, in the order of every table: middle, anterior, posterior deltoid,
supraspinatus, subscapularis, infraspinatus (with teres minor)."""

REFERENCE_MUSCLE = "MD"
"""The ratio reference: F_K = r_K * F_MD, r_MD = 1 by definition."""

MUSCLE_NAMES = {
    "MD": "middle deltoid",
    "AD": "anterior deltoid",
    "PD": "posterior deltoid",
    "SS": "supraspinatus",
    "SC": "subscapularis",
    "IS": "infraspinatus and teres minor",
}
