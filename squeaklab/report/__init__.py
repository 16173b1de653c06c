"""Everything a person looks at: figures, reports and their documents. The only package that
imports matplotlib; the backend and the style are set once, in ``style``."""
