"""netsim.tables: the one aligned-column layout of every printed table."""
from netsim.tables import table_lines, table_text


def test_left_columns_flush_left_numbers_flush_right_rule_under_header():
    rows = [("probe", "unit", "RMS"), ("v(body)", "m/s", "1.5"), ("f(k)", "N", "12.25")]
    assert table_text(rows, left=2) == ("probe    unit    RMS\n"
                                        "-------  ----  -----\n"
                                        "v(body)  m/s     1.5\n"
                                        "f(k)     N     12.25")


def test_free_last_column_is_not_padded_nor_counted_and_indent_prefixes_every_line():
    rows = [("pole", "f_n", "kind"), ("-1", "0.159", "a long description")]
    assert table_lines(rows, rule=False, indent="    ", free_last=True) == [
        "    pole    f_n  kind", "    -1    0.159  a long description"]


def test_no_rows_no_lines():
    assert table_lines([]) == [] and table_text([]) == ""
