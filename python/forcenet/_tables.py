"""Tables of NumPy columns: what stats, pdf and ensemble.load return."""


class Table(dict):
    """A dict of equally long NumPy arrays, one per column, in the column order of
    the CSV that pd-tool (or compress-demo) writes for the same thing.

    ``to_pandas()`` gives a DataFrame where pandas is installed; nothing else
    needs pandas.
    """

    def to_pandas(self):
        try:
            import pandas
        except ImportError as e:  # pandas is optional
            raise ImportError("Table.to_pandas() needs pandas (Debian: python3-pandas)") from e
        return pandas.DataFrame({name: column for name, column in self.items()})

    @property
    def columns(self):
        return list(self.keys())

    def __len__(self):
        # The number of rows, as for a DataFrame; len(list(t)) is the number of columns.
        for column in self.values():
            return len(column)
        return 0

    def __repr__(self):
        return "<forcenet.Table {} rows: {}>".format(len(self), ", ".join(self.keys()))
