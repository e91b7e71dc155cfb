from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.impacts_response_200 import ImpactsResponse200
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    id: str,
    *,
    format_: str | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["format"] = format_

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/simulations/{id}/impacts".format(
            id=quote(str(id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ImpactsResponse200 | Problem | None:
    if response.status_code == 200:
        response_200 = ImpactsResponse200.from_dict(response.json())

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

    if response.status_code == 410:
        response_410 = Problem.from_dict(response.json())

        return response_410

    if response.status_code == 414:
        response_414 = Problem.from_dict(response.json())

        return response_414

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ImpactsResponse200 | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    format_: str | Unset = UNSET,
) -> Response[ImpactsResponse200 | Problem]:
    """The impact log: every impact the metrics counted (time from the start of the record,
    gear, flank, approach velocity, energy, smallest film, largest film load, time below the
    impact level), in time order.

     JSON by default: `{"count": n, "impacts": [{"time_s", "gear", "flank",
    "approach_velocity_m_s", "energy_j", "min_film_m", "peak_load_n", "duration_s",
    "truncated"}, ...]}`. CSV with `format=csv` or `Accept: text/csv`: a header line with
    these names, one line per impact.

    Args:
        id (str):
        format_ (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ImpactsResponse200 | Problem]
    """

    kwargs = _get_kwargs(
        id=id,
        format_=format_,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    format_: str | Unset = UNSET,
) -> ImpactsResponse200 | Problem | None:
    """The impact log: every impact the metrics counted (time from the start of the record,
    gear, flank, approach velocity, energy, smallest film, largest film load, time below the
    impact level), in time order.

     JSON by default: `{"count": n, "impacts": [{"time_s", "gear", "flank",
    "approach_velocity_m_s", "energy_j", "min_film_m", "peak_load_n", "duration_s",
    "truncated"}, ...]}`. CSV with `format=csv` or `Accept: text/csv`: a header line with
    these names, one line per impact.

    Args:
        id (str):
        format_ (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ImpactsResponse200 | Problem
    """

    return sync_detailed(
        id=id,
        client=client,
        format_=format_,
    ).parsed


async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    format_: str | Unset = UNSET,
) -> Response[ImpactsResponse200 | Problem]:
    """The impact log: every impact the metrics counted (time from the start of the record,
    gear, flank, approach velocity, energy, smallest film, largest film load, time below the
    impact level), in time order.

     JSON by default: `{"count": n, "impacts": [{"time_s", "gear", "flank",
    "approach_velocity_m_s", "energy_j", "min_film_m", "peak_load_n", "duration_s",
    "truncated"}, ...]}`. CSV with `format=csv` or `Accept: text/csv`: a header line with
    these names, one line per impact.

    Args:
        id (str):
        format_ (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ImpactsResponse200 | Problem]
    """

    kwargs = _get_kwargs(
        id=id,
        format_=format_,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    format_: str | Unset = UNSET,
) -> ImpactsResponse200 | Problem | None:
    """The impact log: every impact the metrics counted (time from the start of the record,
    gear, flank, approach velocity, energy, smallest film, largest film load, time below the
    impact level), in time order.

     JSON by default: `{"count": n, "impacts": [{"time_s", "gear", "flank",
    "approach_velocity_m_s", "energy_j", "min_film_m", "peak_load_n", "duration_s",
    "truncated"}, ...]}`. CSV with `format=csv` or `Accept: text/csv`: a header line with
    these names, one line per impact.

    Args:
        id (str):
        format_ (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ImpactsResponse200 | Problem
    """

    return (
        await asyncio_detailed(
            id=id,
            client=client,
            format_=format_,
        )
    ).parsed
