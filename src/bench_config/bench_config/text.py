"""Words of the messages and reports users read: counts with their noun in the right number."""


def plural(n: int, word: str, words: str | None = None) -> str:
    """'1 squeal', '2 squeals', '1 false alarm': a count with its noun (words: an irregular plural)."""
    return f'{n} {word if n == 1 else (words or word + "s")}'
