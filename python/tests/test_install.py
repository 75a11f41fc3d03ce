def test_placeholder(): raise AssertionError('not written')
