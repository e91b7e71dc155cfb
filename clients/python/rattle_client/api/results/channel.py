from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.channel_response_200 import ChannelResponse200
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    id: str,
    name: str,
    *,
    from_s: float | Unset = UNSET,
    to_s: float | Unset = UNSET,
    from_hz: float | Unset = UNSET,
    to_hz: float | Unset = UNSET,
    points: int | Unset = UNSET,
    format_: str | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["from_s"] = from_s

    params["to_s"] = to_s

    params["from_hz"] = from_hz

    params["to_hz"] = to_hz

    params["points"] = points

    params["format"] = format_

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/simulations/{id}/channels/{name}".format(
            id=quote(str(id), safe=""),
            name=quote(str(name), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ChannelResponse200 | Problem | None:
    if response.status_code == 200:
        response_200 = ChannelResponse200.from_dict(response.json())

        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

    if response.status_code == 414:
        response_414 = Problem.from_dict(response.json())

        return response_414

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ChannelResponse200 | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    name: str,
    *,
    client: AuthenticatedClient | Client,
    from_s: float | Unset = UNSET,
    to_s: float | Unset = UNSET,
    from_hz: float | Unset = UNSET,
    to_hz: float | Unset = UNSET,
    points: int | Unset = UNSET,
    format_: str | Unset = UNSET,
) -> Response[ChannelResponse200 | Problem]:
    """One channel of the result, in a window, as samples or as a min/max envelope.

     Time histories by name (`x1`), spectra as `spectrum:` and the name (`spectrum:x1`); the
    summary's `channels` lists them. The window is `from_s`..`to_s` (spectra:
    `from_hz`..`to_hz`), both included, default the whole channel. With `points`, a window of
    more than `2 x points` samples comes as `points` buckets of consecutive samples (bucket
    `b` of `n` starts at sample `floor(b n / points)` of the window) with each bucket's exact
    minimum and maximum; otherwise every sample. JSON by default; `format=f64` or `f32`
    answers little-endian floats (samples, or min and max of each bucket in turn), described
    by the `X-Rattle-*` headers.

    Args:
        id (str):
        name (str):
        from_s (float | Unset):
        to_s (float | Unset):
        from_hz (float | Unset):
        to_hz (float | Unset):
        points (int | Unset):
        format_ (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ChannelResponse200 | Problem]
    """

    kwargs = _get_kwargs(
        id=id,
        name=name,
        from_s=from_s,
        to_s=to_s,
        from_hz=from_hz,
        to_hz=to_hz,
        points=points,
        format_=format_,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    id: str,
    name: str,
    *,
    client: AuthenticatedClient | Client,
    from_s: float | Unset = UNSET,
    to_s: float | Unset = UNSET,
    from_hz: float | Unset = UNSET,
    to_hz: float | Unset = UNSET,
    points: int | Unset = UNSET,
    format_: str | Unset = UNSET,
) -> ChannelResponse200 | Problem | None:
    """One channel of the result, in a window, as samples or as a min/max envelope.

     Time histories by name (`x1`), spectra as `spectrum:` and the name (`spectrum:x1`); the
    summary's `channels` lists them. The window is `from_s`..`to_s` (spectra:
    `from_hz`..`to_hz`), both included, default the whole channel. With `points`, a window of
    more than `2 x points` samples comes as `points` buckets of consecutive samples (bucket
    `b` of `n` starts at sample `floor(b n / points)` of the window) with each bucket's exact
    minimum and maximum; otherwise every sample. JSON by default; `format=f64` or `f32`
    answers little-endian floats (samples, or min and max of each bucket in turn), described
    by the `X-Rattle-*` headers.

    Args:
        id (str):
        name (str):
        from_s (float | Unset):
        to_s (float | Unset):
        from_hz (float | Unset):
        to_hz (float | Unset):
        points (int | Unset):
        format_ (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ChannelResponse200 | Problem
    """

    return sync_detailed(
        id=id,
        name=name,
        client=client,
        from_s=from_s,
        to_s=to_s,
        from_hz=from_hz,
        to_hz=to_hz,
        points=points,
        format_=format_,
    ).parsed


async def asyncio_detailed(
    id: str,
    name: str,
    *,
    client: AuthenticatedClient | Client,
    from_s: float | Unset = UNSET,
    to_s: float | Unset = UNSET,
    from_hz: float | Unset = UNSET,
    to_hz: float | Unset = UNSET,
    points: int | Unset = UNSET,
    format_: str | Unset = UNSET,
) -> Response[ChannelResponse200 | Problem]:
    """One channel of the result, in a window, as samples or as a min/max envelope.

     Time histories by name (`x1`), spectra as `spectrum:` and the name (`spectrum:x1`); the
    summary's `channels` lists them. The window is `from_s`..`to_s` (spectra:
    `from_hz`..`to_hz`), both included, default the whole channel. With `points`, a window of
    more than `2 x points` samples comes as `points` buckets of consecutive samples (bucket
    `b` of `n` starts at sample `floor(b n / points)` of the window) with each bucket's exact
    minimum and maximum; otherwise every sample. JSON by default; `format=f64` or `f32`
    answers little-endian floats (samples, or min and max of each bucket in turn), described
    by the `X-Rattle-*` headers.

    Args:
        id (str):
        name (str):
        from_s (float | Unset):
        to_s (float | Unset):
        from_hz (float | Unset):
        to_hz (float | Unset):
        points (int | Unset):
        format_ (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ChannelResponse200 | Problem]
    """

    kwargs = _get_kwargs(
        id=id,
        name=name,
        from_s=from_s,
        to_s=to_s,
        from_hz=from_hz,
        to_hz=to_hz,
        points=points,
        format_=format_,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    id: str,
    name: str,
    *,
    client: AuthenticatedClient | Client,
    from_s: float | Unset = UNSET,
    to_s: float | Unset = UNSET,
    from_hz: float | Unset = UNSET,
    to_hz: float | Unset = UNSET,
    points: int | Unset = UNSET,
    format_: str | Unset = UNSET,
) -> ChannelResponse200 | Problem | None:
    """One channel of the result, in a window, as samples or as a min/max envelope.

     Time histories by name (`x1`), spectra as `spectrum:` and the name (`spectrum:x1`); the
    summary's `channels` lists them. The window is `from_s`..`to_s` (spectra:
    `from_hz`..`to_hz`), both included, default the whole channel. With `points`, a window of
    more than `2 x points` samples comes as `points` buckets of consecutive samples (bucket
    `b` of `n` starts at sample `floor(b n / points)` of the window) with each bucket's exact
    minimum and maximum; otherwise every sample. JSON by default; `format=f64` or `f32`
    answers little-endian floats (samples, or min and max of each bucket in turn), described
    by the `X-Rattle-*` headers.

    Args:
        id (str):
        name (str):
        from_s (float | Unset):
        to_s (float | Unset):
        from_hz (float | Unset):
        to_hz (float | Unset):
        points (int | Unset):
        format_ (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ChannelResponse200 | Problem
    """

    return (
        await asyncio_detailed(
            id=id,
            name=name,
            client=client,
            from_s=from_s,
            to_s=to_s,
            from_hz=from_hz,
            to_hz=to_hz,
            points=points,
            format_=format_,
        )
    ).parsed
